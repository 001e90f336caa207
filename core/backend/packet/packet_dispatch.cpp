// Compiled for the baseline: decides which packet renderer may run.
#include <cstddef>
#include <initializer_list>

#include "core/backend/packet/packet_render.h"

namespace hvc::simd {

const char* packet_isa_name(PacketIsa isa) {
  switch (isa) {
    case PacketIsa::kAvx512:
      return "AVX-512";
    case PacketIsa::kAvx2:
      return "AVX2";
    case PacketIsa::kNone:
      break;
  }
  return "none";
}

PacketIsa best_packet_isa() {
  __builtin_cpu_init();
  if (__builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq") &&
      __builtin_cpu_supports("avx512bw") && __builtin_cpu_supports("avx512vl")) {
    return PacketIsa::kAvx512;
  }
  if (__builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma")) return PacketIsa::kAvx2;
  return PacketIsa::kNone;
}

bool packet_render_fits(const RenderVolumes& v) {
  constexpr std::size_t kGatherLimit = std::size_t{1} << 31;
  for (const VolumeView* view : {&v.geometry, &v.colour, &v.overlay, &v.lighting, &v.gradient[0],
                                 &v.gradient[1], &v.gradient[2]}) {
    if (view->present() && view->dims.count() >= kGatherLimit) return false;
  }
  return true;
}

}  // namespace hvc::simd
