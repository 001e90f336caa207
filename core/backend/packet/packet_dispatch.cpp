// Compiled for the baseline: decides whether the x86-64-v4 packet renderer may run.
#include "core/backend/packet/packet_render.h"

#include <cstddef>
#include <initializer_list>

namespace hvc::simd {

bool packet_render_supported() {
  __builtin_cpu_init();
  return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq") &&
         __builtin_cpu_supports("avx512bw") && __builtin_cpu_supports("avx512vl");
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
