// PNG and JPEG files: lossless and lossy round trips, and broken input refused with a message.
#include "core/image/image_io.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <utility>

#include "kernels/image/yuv420.h"

#include "test_support.h"

namespace hvc {
namespace {

Rgb8Image gradient_image(int w, int h) {
  Rgb8Image img{w, h, std::vector<std::uint8_t>(std::size_t(w) * h * 3)};
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      std::uint8_t* p = &img.pixels[(std::size_t(y) * w + x) * 3];
      p[0] = std::uint8_t(x * 255 / (w - 1));
      p[1] = std::uint8_t(y * 255 / (h - 1));
      p[2] = 128;
    }
  return img;
}

TEST(ImageIo, PngRoundTripIsLossless) {
  testing::TempDir dir;
  const Rgb8Image img = gradient_image(37, 23);
  ASSERT_TRUE(write_png_file(dir.file("a.png"), img).ok());
  auto back = read_png_file(dir.file("a.png"));
  ASSERT_TRUE(back.ok());
  EXPECT_EQ(back->width, 37);
  EXPECT_EQ(back->pixels, img.pixels);
}

TEST(ImageIo, JpegFromYuvPlanesMatchesJpegFromRgbAtOddSizes) {
  for (auto [w, h] : {std::pair{37, 23}, std::pair{64, 48}, std::pair{1, 1}, std::pair{2, 7}}) {
    const Rgb8Image img =
        w > 2 ? gradient_image(w, h)
              : Rgb8Image{w, h, std::vector<std::uint8_t>(std::size_t(w) * h * 3, 200)};
    const Yuv420Layout l = yuv420_layout(w, h);
    std::vector<std::uint8_t> planes(l.total_bytes());
    for (int cy = 0; cy < l.chroma_height; ++cy)
      for (int cx = 0; cx < l.chroma_width; ++cx)
        rgb_to_yuv420_block(img.pixels.data(), l, cx, cy, planes.data());
    JpegEncoder encoder;
    std::vector<std::uint8_t> from_planes, from_rgb;
    ASSERT_TRUE(encoder.encode_yuv420(planes.data(), w, h, 90, from_planes).ok()) << w << "x" << h;
    ASSERT_TRUE(
        encoder.encode(img.pixels.data(), w, h, {90, ChromaSubsampling::k420}, from_rgb).ok());
    auto a = decode_jpeg(from_planes.data(), from_planes.size());
    auto b = decode_jpeg(from_rgb.data(), from_rgb.size());
    ASSERT_TRUE(a.ok() && b.ok());
    ASSERT_EQ(a->width, w);
    ASSERT_EQ(a->height, h);
    // The same transform and downsampling, rounded in float here and in fixed point there: a
    // level of YCbCr moves a quantised coefficient now and then, no more.
    int worst = 0;
    double mean = 0;
    for (std::size_t i = 0; i < a->pixels.size(); ++i) {
      const int d = std::abs(int(a->pixels[i]) - int(b->pixels[i]));
      worst = std::max(worst, d);
      mean += double(d) / double(a->pixels.size());
    }
    EXPECT_LE(worst, 6) << w << "x" << h;
    EXPECT_LT(mean, 0.5) << w << "x" << h;
  }
  JpegEncoder encoder;
  std::vector<std::uint8_t> planes(6), out;
  EXPECT_FALSE(encoder.encode_yuv420(planes.data(), 1, 1, 0, out).ok());
  EXPECT_FALSE(encoder.encode_yuv420(planes.data(), 0, 1, 90, out).ok());
}

TEST(ImageIo, JpegRoundTripIsCloseAtEverySubsampling) {
  const Rgb8Image img = gradient_image(64, 48);
  for (auto s : {ChromaSubsampling::k444, ChromaSubsampling::k422, ChromaSubsampling::k420}) {
    auto bytes = encode_jpeg(img, {90, s});
    ASSERT_TRUE(bytes.ok());
    auto back = decode_jpeg(bytes->data(), bytes->size());
    ASSERT_TRUE(back.ok());
    ASSERT_EQ(back->pixels.size(), img.pixels.size());
    double err = 0;
    for (std::size_t i = 0; i < img.pixels.size(); ++i)
      err += std::abs(int(back->pixels[i]) - int(img.pixels[i]));
    EXPECT_LT(err / double(img.pixels.size()), 3.0);
  }
}

TEST(ImageIo, RefusesBrokenJpegAndPngAndBadOptions) {
  const std::vector<std::uint8_t> junk{0xff, 0xd8, 0xff, 0x00, 0x12};
  EXPECT_FALSE(decode_jpeg(junk.data(), junk.size()).ok());
  testing::TempDir dir;
  EXPECT_FALSE(read_png_file(dir.write("b.png", "not a png")).ok());
  EXPECT_NE(encode_jpeg(gradient_image(8, 8), {0, ChromaSubsampling::k420})
                .status()
                .message()
                .find("quality"),
            std::string::npos);
  EXPECT_NE(write_image_file(dir.file("c.bmp"), gradient_image(8, 8)).message().find(".png"),
            std::string::npos);
  EXPECT_FALSE(parse_subsampling("411").ok());
}

}  // namespace
}  // namespace hvc
