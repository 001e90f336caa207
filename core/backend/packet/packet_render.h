// The CPU backend's packet renderer: 8x4 pixels at once, one ray per lane of two AVX-512
// registers, through the same per-sample math as one ray (kernels/render/ray_march.h
// instantiated for 32 lanes, core/backend/packet/simd_lanes.h). Each ray's setup (box, bands,
// the overlay's sphere trace) and its finish (the overlay's surface, the background) run per
// lane in the scalar code.
#pragma once

#include <cstdint>

#include "kernels/render/ray_march.h"

namespace hvc::simd {

// Whether this CPU runs the packet renderer (AVX-512 F, DQ, BW and VL), and whether it can read
// these volumes (a gather's index is 32 bits: every volume under 2^31 values).
bool packet_render_supported();
bool packet_render_fits(const RenderVolumes& volumes);

// Rows of tiles first, first + stride, ... (a tile is 8x4 pixels; the image need not be a
// multiple of the tile); returns the samples taken. Call only where both of the above hold.
std::uint64_t render_tile_rows(const RenderParams& rp, const RenderVolumes& volumes, int first,
                               int stride, unsigned char* rgb8, float* rgb);

}  // namespace hvc::simd
