// Every backend this build and machine can run: the CPU reference always, CUDA where a device
// exists (tests say when it does not).
#pragma once

#include <memory>
#include <vector>

#include "core/backend/backend.h"

namespace hvc::testing {

inline std::vector<std::unique_ptr<Backend>> available_backends() {
  std::vector<std::unique_ptr<Backend>> out;
  out.push_back(make_cpu_backend());
  if (cuda_device_count() > 0) {
    auto cuda = make_backend(BackendKind::kCuda);
    if (cuda.ok()) out.push_back(std::move(cuda).value());
  }
  return out;
}

// The backends and, where the CPU's default is its AVX-512 packet renderer, the CPU one ray at a
// time as well: every path that renders, for the renderer's hard cases.
inline std::vector<std::unique_ptr<Backend>> render_paths() {
  std::vector<std::unique_ptr<Backend>> out = available_backends();
  BackendOptions one_ray;
  one_ray.cpu_packets = CpuPackets::kOff;
  auto scalar = make_cpu_backend(one_ray);
  if (scalar->describe() != out.front()->describe()) out.push_back(std::move(scalar));
  return out;
}

}  // namespace hvc::testing
