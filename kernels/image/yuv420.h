// 8-bit RGB to planar YCbCr 4:2:0 (JFIF: BT.601 full range, the colour space of JPEG), written
// once for the CPU and CUDA backends, so a frame can leave the GPU at half the bytes of RGB and
// go straight into libjpeg-turbo's planar encoder (no colour conversion or downsampling there).
//
// Planes follow libjpeg-turbo's 4:2:0 plane sizes: luma padded to even width and height (the
// last column and row repeated), chroma half of that; Y, then Cb, then Cr, each tightly packed.
// One call converts one 2x2 luma block and its chroma sample.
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

// The JFIF transform (ITU-T T.871) in 16-bit fixed point, rounded as libjpeg rounds it (luma
// half up, chroma half down, so 255.5 stays 255): Y in [0, 255], Cb and Cr centred on 128.
// Integer arithmetic makes the planes exact and identical on host and device, and identical to
// libjpeg-turbo's own conversion, so a JPEG from these planes is the JPEG it makes from RGB.
HVC_HD inline int jfif_luma(int r, int g, int b) {
  return (19595 * r + 38470 * g + 7471 * b + 32768) >> 16;
}
HVC_HD inline int jfif_cb(int r, int g, int b) {
  return (-11059 * r - 21709 * g + 32768 * b + (128 << 16) + 32767) >> 16;
}
HVC_HD inline int jfif_cr(int r, int g, int b) {
  return (32768 * r - 27439 * g - 5329 * b + (128 << 16) + 32767) >> 16;
}

// Converts the 2x2 block whose chroma sample is (cx, cy) from `rgb` (width * height * 3, top
// row first) into `planes` laid out by `l`. Chroma: the four pixels' values summed with
// libjpeg's alternating bias (1 on even columns, 2 on odd), divided by four.
HVC_HD inline void rgb_to_yuv420_block(const std::uint8_t* rgb, const Yuv420Layout& l, int cx,
                                       int cy, std::uint8_t* planes) {
  std::uint8_t* y_plane = planes;
  std::uint8_t* cb_plane = planes + l.luma_bytes();
  std::uint8_t* cr_plane = cb_plane + l.chroma_bytes();
  int cb = 0, cr = 0;
  for (int dy = 0; dy < 2; ++dy)
    for (int dx = 0; dx < 2; ++dx) {
      const int x = 2 * cx + dx, y = 2 * cy + dy;
      // The padding column and row repeat the image's last ones.
      const int sx = x < l.width ? x : l.width - 1;
      const int sy = y < l.height ? y : l.height - 1;
      const std::uint8_t* p = rgb + (std::size_t(sy) * l.width + sx) * 3;
      y_plane[std::size_t(y) * l.luma_width + x] =
          static_cast<std::uint8_t>(jfif_luma(p[0], p[1], p[2]));
      cb += jfif_cb(p[0], p[1], p[2]);
      cr += jfif_cr(p[0], p[1], p[2]);
    }
  const int bias = (cx & 1) ? 2 : 1;
  const std::size_t c = std::size_t(cy) * l.chroma_width + cx;
  cb_plane[c] = static_cast<std::uint8_t>((cb + bias) >> 2);
  cr_plane[c] = static_cast<std::uint8_t>((cr + bias) >> 2);
}

// The blocks of chroma rows [cy_begin, cy_end): the host's loop (the CPU backend hands row ranges
// to its threads; tools and tests convert whole images with 0 .. chroma_height).
inline void rgb_to_yuv420_rows(const std::uint8_t* rgb, const Yuv420Layout& l, int cy_begin,
                               int cy_end, std::uint8_t* planes) {
  for (int cy = cy_begin; cy < cy_end; ++cy)
    for (int cx = 0; cx < l.chroma_width; ++cx) rgb_to_yuv420_block(rgb, l, cx, cy, planes);
}

}  // namespace hvc
