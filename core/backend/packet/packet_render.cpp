// Compiled for x86-64-v4 alone (core/CMakeLists.txt): called only where the CPU has AVX-512
// (packet_dispatch.cpp). Everything here is inlined into render_tile_rows (flatten), so that
// this file emits no out-of-line copy of a shared inline function built with AVX-512 which the
// linker could pick for the baseline code; a build step checks it
// (cmake/check_packet_symbols.cmake).
#include "core/backend/packet/packet_render.h"

#include "core/backend/packet/packet_tile.h"
#include "core/backend/packet/simd_lanes.h"

namespace hvc::simd {

// Two registers of 16 lanes: two chains of gathers in flight (the march waits on their
// latency; four registers were slower). A tile of 8x4 pixels, neighbours in both directions,
// so that its rays stay together.
__attribute__((flatten)) std::uint64_t render_tile_rows(const RenderParams& rp,
                                                        const RenderVolumes& volumes, int first,
                                                        int stride, unsigned char* rgb8,
                                                        float* rgb) {
  return render_tile_rows_of<FloatLanes<2>, 8>(rp, volumes, first, stride, rgb8, rgb);
}

}  // namespace hvc::simd
