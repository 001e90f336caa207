// 8-bit RGB to planar YCbCr 4:2:0 (JFIF: BT.601 full range, the colour space of JPEG), written
// once for the CPU and CUDA backends, so a frame can leave the GPU at half the bytes of RGB and
// go straight into libjpeg-turbo's planar encoder (no colour conversion or downsampling there).
//
// Planes follow libjpeg-turbo's 4:2:0 plane sizes: luma padded to even width and height (the
// last column and row repeated), chroma half of that; Y, then Cb, then Cr, each tightly packed.
// One call converts one 2x2 luma block and its chroma sample; chroma is the mean of the four
// pixels' chroma, as libjpeg's h2v2 downsampling takes it.
#pragma once

#include <cstddef>
#include <cstdint>

#include "kernels/hd.h"

namespace hvc {

struct Yuv420Layout {
  int width = 0, height = 0;                // the image
  int luma_width = 0, luma_height = 0;      // padded to even
  int chroma_width = 0, chroma_height = 0;  // half the padded luma
  HVC_HD std::size_t luma_bytes() const { return std::size_t(luma_width) * luma_height; }
  HVC_HD std::size_t chroma_bytes() const { return std::size_t(chroma_width) * chroma_height; }
  HVC_HD std::size_t total_bytes() const { return luma_bytes() + 2 * chroma_bytes(); }
};

HVC_HD inline Yuv420Layout yuv420_layout(int width, int height) {
  Yuv420Layout l;
  l.width = width;
  l.height = height;
  l.luma_width = width + (width & 1);
  l.luma_height = height + (height & 1);
  l.chroma_width = l.luma_width / 2;
  l.chroma_height = l.luma_height / 2;
  return l;
}

HVC_HD inline std::uint8_t round_to_byte(float v) {
  const float c = v < 0.0f ? 0.0f : (v > 255.0f ? 255.0f : v);
  return static_cast<std::uint8_t>(c + 0.5f);
}

// The JFIF transform (ITU-T T.871): Y in [0, 255], Cb and Cr centred on 128.
HVC_HD inline float jfif_luma(float r, float g, float b) {
  return 0.299f * r + 0.587f * g + 0.114f * b;
}
HVC_HD inline float jfif_cb(float r, float g, float b) {
  return -0.168736f * r - 0.331264f * g + 0.5f * b + 128.0f;
}
HVC_HD inline float jfif_cr(float r, float g, float b) {
  return 0.5f * r - 0.418688f * g - 0.081312f * b + 128.0f;
}

// Converts the 2x2 block whose chroma sample is (cx, cy) from `rgb` (width * height * 3, top
// row first) into `planes` laid out by `l`.
HVC_HD inline void rgb_to_yuv420_block(const std::uint8_t* rgb, const Yuv420Layout& l, int cx,
                                       int cy, std::uint8_t* planes) {
  std::uint8_t* y_plane = planes;
  std::uint8_t* cb_plane = planes + l.luma_bytes();
  std::uint8_t* cr_plane = cb_plane + l.chroma_bytes();
  float cb = 0.0f, cr = 0.0f;
  for (int dy = 0; dy < 2; ++dy)
    for (int dx = 0; dx < 2; ++dx) {
      const int x = 2 * cx + dx, y = 2 * cy + dy;
      // The padding column and row repeat the image's last ones.
      const int sx = x < l.width ? x : l.width - 1;
      const int sy = y < l.height ? y : l.height - 1;
      const std::uint8_t* p = rgb + (std::size_t(sy) * l.width + sx) * 3;
      const float r = p[0], g = p[1], b = p[2];
      y_plane[std::size_t(y) * l.luma_width + x] = round_to_byte(jfif_luma(r, g, b));
      cb += jfif_cb(r, g, b);
      cr += jfif_cr(r, g, b);
    }
  const std::size_t c = std::size_t(cy) * l.chroma_width + cx;
  cb_plane[c] = round_to_byte(0.25f * cb);
  cr_plane[c] = round_to_byte(0.25f * cr);
}

}  // namespace hvc
