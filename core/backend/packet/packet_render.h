// The CPU backend's packet renderer: a tile of pixels at once, one ray per lane, through the
// same per-sample math as one ray (kernels/render/ray_march.h instantiated for packets: 8x4
// pixels in two AVX-512 registers, simd_lanes.h, or 4x4 in two AVX2 registers,
// simd_lanes_avx2.h). Each ray's
// setup (box, bands, the overlay's sphere trace) and its finish (the overlay's surface, the
// background) run per lane in the scalar code (packet_tile.h).
#pragma once

#include <cstdint>

#include "kernels/render/ray_march.h"

namespace hvc::simd {

// The instruction sets the packets are built for, best last.
enum class PacketIsa { kNone, kAvx2, kAvx512 };
const char* packet_isa_name(PacketIsa isa);

// The best one this CPU runs: AVX-512 F, DQ, BW and VL; else AVX2 with FMA; else none.
PacketIsa best_packet_isa();
// Whether the packets can read these volumes (a gather's index is 32 bits: every volume under
// 2^31 values).
bool packet_render_fits(const RenderVolumes& volumes);

// Rows of tiles first, first + stride, ... (the image need not be a multiple of the tile);
// returns the samples taken. Call only where the CPU runs the instruction set named and the
// volumes fit.
std::uint64_t render_tile_rows(const RenderParams& rp, const RenderVolumes& volumes, int first,
                               int stride, unsigned char* rgb8, float* rgb);  // AVX-512
std::uint64_t render_tile_rows_avx2(const RenderParams& rp, const RenderVolumes& volumes, int first,
                                    int stride, unsigned char* rgb8, float* rgb);

}  // namespace hvc::simd
