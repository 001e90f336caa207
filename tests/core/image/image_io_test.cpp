// PNG and JPEG files: lossless and lossy round trips, and broken input refused with a message.
#include "core/image/image_io.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <utility>

#include <turbojpeg.h>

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

// The planes are libjpeg-turbo's own RGB -> YCbCr 4:2:0 (tjEncodeYUV3), so the JPEG made from
// them is byte for byte the JPEG made from RGB where the image fills its 16x16 blocks: the
// planar path changes speed, not the image.
TEST(ImageIo, JpegFromYuvPlanesIsTheJpegFromRgb) {
  for (auto [w, h] : {std::pair{37, 23}, std::pair{64, 48}, std::pair{1, 1}, std::pair{2, 7}}) {
    Rgb8Image img = gradient_image(std::max(w, 2), std::max(h, 2));
    img.width = w;
    img.height = h;
    img.pixels.resize(std::size_t(w) * h * 3);
    for (std::size_t i = 0; i < img.pixels.size(); ++i)
      img.pixels[i] = std::uint8_t(img.pixels[i] ^ std::uint8_t(i * 37));  // every colour
    const Yuv420Layout l = yuv420_layout(w, h);
    std::vector<std::uint8_t> planes(l.total_bytes());
    rgb_to_yuv420_rows(img.pixels.data(), l, 0, l.chroma_height, planes.data());
    std::vector<std::uint8_t> theirs(tjBufSizeYUV2(w, 1, h, TJSAMP_420));
    tjhandle t = tjInitCompress();
    ASSERT_EQ(
        tjEncodeYUV3(t, img.pixels.data(), w, 0, h, TJPF_RGB, theirs.data(), 1, TJSAMP_420, 0), 0);
    tjDestroy(t);
    EXPECT_EQ(planes, theirs) << w << "x" << h;
    JpegEncoder encoder;
    std::vector<std::uint8_t> from_planes, from_rgb;
    ASSERT_TRUE(encoder.encode_yuv420(planes.data(), w, h, 90, from_planes).ok()) << w << "x" << h;
    ASSERT_TRUE(
        encoder.encode(img.pixels.data(), w, h, {90, ChromaSubsampling::k420}, from_rgb).ok());
    auto back = decode_jpeg(from_planes.data(), from_planes.size());
    auto reference = decode_jpeg(from_rgb.data(), from_rgb.size());
    ASSERT_TRUE(back.ok() && reference.ok());
    EXPECT_EQ(back->width, w);
    EXPECT_EQ(back->height, h);
    if (w % 16 == 0 && h % 16 == 0) {
      EXPECT_EQ(from_planes, from_rgb) << w << "x" << h;
    } else {
      // Past the image, libjpeg fills the last 16x16 block from the planes' edge in one path and
      // from the pixels' edge in the other, which moves the quantised edge blocks of this noise
      // image a little; inside the whole blocks only the decoder's chroma upsampling, which reads
      // the neighbouring block's chroma, carries a trace of it.
      int worst = 0, inside = 0;
      const int full_w = w / 16 * 16, full_h = h / 16 * 16;
      for (int y = 0; y < h; ++y)
        for (int x = 0; x < w * 3; ++x) {
          const std::size_t i = std::size_t(y) * w * 3 + x;
          const int d = std::abs(int(back->pixels[i]) - int(reference->pixels[i]));
          worst = std::max(worst, d);
          if (y < full_h && x < full_w * 3) inside = std::max(inside, d);
        }
      std::printf("[ measure  ] %dx%d: decoded images differ by %d in whole blocks, %d at most\n",
                  w, h, inside, worst);
      EXPECT_LE(inside, 2) << w << "x" << h;
      EXPECT_LE(worst, 32) << w << "x" << h;
    }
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
