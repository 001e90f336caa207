// Compiled for x86-64-v3 alone (core/CMakeLists.txt): called only where the CPU has AVX2 and
// FMA but not AVX-512 (packet_dispatch.cpp). Flattened and checked as packet_render.cpp is.
#include "core/backend/packet/packet_render.h"
#include "core/backend/packet/packet_tile.h"
#include "core/backend/packet/simd_lanes_avx2.h"

namespace hvc::simd {

// Two registers of 8 lanes, two chains of gathers in flight (see packet_render.cpp), a tile of
// 4x4 pixels: at VTK's work 1.38x the AVX-512 time on the dev machine, against 1.76x for one
// register and 1.83x for four.
__attribute__((flatten)) std::uint64_t render_tile_rows_avx2(const RenderParams& rp,
                                                             const RenderVolumes& volumes,
                                                             int first, int stride,
                                                             unsigned char* rgb8, float* rgb) {
  return render_tile_rows_of<Float8Lanes<2>, 4>(rp, volumes, first, stride, rgb8, rgb);
}

}  // namespace hvc::simd
