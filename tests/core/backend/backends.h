// Every backend this build and machine can run: the CPU reference always, CUDA where a device
// exists (tests say when it does not).
#pragma once

#include <memory>
#include <vector>

#include "core/backend/backend.h"

namespace hvc::testing {

// The CUDA backend reading volumes through the software trilinear filter, the CPU's arithmetic,
// so that the tight CPU/CUDA comparisons hold; its default, hardware-filtered textures with
// 8-bit weights, is compared within that filter's precision on its own
// (Renderer.CudaTexturesMatchTheCpuReferenceWithinTheirFilterPrecision).
inline BackendOptions cuda_software_filter() {
  BackendOptions options;
  options.cuda_textures = false;
  return options;
}

inline std::vector<std::unique_ptr<Backend>> available_backends() {
  std::vector<std::unique_ptr<Backend>> out;
  out.push_back(make_cpu_backend());
  if (cuda_device_count() > 0) {
    auto cuda = make_backend(BackendKind::kCuda, cuda_software_filter());
    if (cuda.ok()) out.push_back(std::move(cuda).value());
  }
  return out;
}

// The backends and the CPU's other render paths this CPU runs (AVX2 packets where its default
// is AVX-512, and one ray at a time where its default is packets): every path that renders,
// for the renderer's hard cases.
inline std::vector<std::unique_ptr<Backend>> render_paths() {
  std::vector<std::unique_ptr<Backend>> out = available_backends();
  for (CpuPackets path : {CpuPackets::kAvx2, CpuPackets::kOff}) {
    BackendOptions options;
    options.cpu_packets = path;
    auto cpu = make_cpu_backend(options);
    bool seen = false;
    for (const auto& b : out) seen = seen || b->describe() == cpu->describe();
    if (!seen) out.push_back(std::move(cpu));
  }
  return out;
}

}  // namespace hvc::testing
