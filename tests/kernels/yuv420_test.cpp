// RGB to JFIF YCbCr 4:2:0: the colour transform of T.871 in libjpeg's fixed point, chroma as
// the mean of each 2x2 block, and odd sizes padded by repeating the last column and row
// (libjpeg-turbo's planes; tests/core/image checks them against tjEncodeYUV3 exactly).
#include "kernels/image/yuv420.h"

#include <gtest/gtest.h>

#include <vector>

namespace hvc {
namespace {

std::vector<std::uint8_t> convert(const std::vector<std::uint8_t>& rgb, int w, int h) {
  const Yuv420Layout l = yuv420_layout(w, h);
  std::vector<std::uint8_t> planes(l.total_bytes(), 0xAB);
  rgb_to_yuv420_rows(rgb.data(), l, 0, l.chroma_height, planes.data());
  return planes;
}

TEST(Yuv420, PlaneSizesPadOddImagesToEvenLuma) {
  const Yuv420Layout one = yuv420_layout(1, 1);
  EXPECT_EQ(one.luma_width, 2);
  EXPECT_EQ(one.luma_height, 2);
  EXPECT_EQ(one.chroma_width, 1);
  EXPECT_EQ(one.total_bytes(), 6u);
  const Yuv420Layout hd = yuv420_layout(1920, 1080);
  EXPECT_EQ(hd.total_bytes(), 1920u * 1080u * 3u / 2u);  // half the bytes of RGB
  const Yuv420Layout odd = yuv420_layout(37, 23);
  EXPECT_EQ(odd.luma_width, 38);
  EXPECT_EQ(odd.chroma_height, 12);
}

TEST(Yuv420, GreyHasNeutralChromaAndPrimariesFollowJfif) {
  const std::vector<std::uint8_t> grey(2 * 2 * 3, 77);
  const auto g = convert(grey, 2, 2);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(g[i], 77);
  EXPECT_EQ(g[4], 128);
  EXPECT_EQ(g[5], 128);
  std::vector<std::uint8_t> red(2 * 2 * 3, 0);
  for (int i = 0; i < 4; ++i) red[std::size_t(i) * 3] = 255;
  const auto r = convert(red, 2, 2);
  EXPECT_EQ(r[0], 76);   // 0.299 * 255
  EXPECT_EQ(r[4], 85);   // 128 - 0.168736 * 255
  EXPECT_EQ(r[5], 255);  // 128 + 0.5 * 255 = 255.5, rounded half down as libjpeg does
  const auto black = convert(std::vector<std::uint8_t>(12, 0), 2, 2);
  const auto white = convert(std::vector<std::uint8_t>(12, 255), 2, 2);
  EXPECT_EQ(black[0], 0);
  EXPECT_EQ(white[0], 255);
  EXPECT_EQ(white[4], 128);
}

TEST(Yuv420, ChromaIsTheMeanOfItsBlock) {
  // One white and three black pixels: Cb and Cr stay neutral, luma keeps each pixel.
  std::vector<std::uint8_t> rgb(2 * 2 * 3, 0);
  rgb[0] = rgb[1] = rgb[2] = 255;
  const auto p = convert(rgb, 2, 2);
  EXPECT_EQ(p[0], 255);
  EXPECT_EQ(p[1], 0);
  EXPECT_EQ(p[4], 128);
  // Two blue and two yellow pixels average to a neutral chroma as well.
  std::vector<std::uint8_t> by = {0, 0, 255, 255, 255, 0, 255, 255, 0, 0, 0, 255};
  const auto q = convert(by, 2, 2);
  EXPECT_NEAR(q[4], 128, 1);
  EXPECT_NEAR(q[5], 128, 1);
}

TEST(Yuv420, PaddingRepeatsTheLastColumnAndRow) {
  const int w = 3, h = 3;
  std::vector<std::uint8_t> rgb(std::size_t(w) * h * 3);
  for (int i = 0; i < w * h; ++i)
    rgb[std::size_t(i) * 3] = rgb[std::size_t(i) * 3 + 1] = rgb[std::size_t(i) * 3 + 2] =
        std::uint8_t(20 * i);
  const Yuv420Layout l = yuv420_layout(w, h);
  const auto p = convert(rgb, w, h);
  for (int y = 0; y < l.luma_height; ++y)
    for (int x = 0; x < l.luma_width; ++x) {
      const int sx = x < w ? x : w - 1, sy = y < h ? y : h - 1;
      EXPECT_EQ(p[std::size_t(y) * l.luma_width + x], 20 * (sy * w + sx)) << x << "," << y;
    }
  // No byte of the planes is left unwritten.
  for (std::uint8_t b : p) EXPECT_NE(b, 0xAB);
}

}  // namespace
}  // namespace hvc
