// Every backend this build and machine can run: the CPU reference always, CUDA where a device
// exists (tests say when it does not).
#pragma once

#include <gtest/gtest.h>

#include <memory>
#include <string>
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

// The render paths by name, for tests parameterised over them (TEST_P): every name is
// instantiated on every machine, and a path this build or machine cannot run shows as a skip
// with the reason rather than disappearing.
inline const std::vector<std::string>& render_path_names() {
  static const std::vector<std::string> names{"cpu", "cpu_avx2", "cpu_one_ray", "cuda"};
  return names;
}

// The backend a path name stands for: "cpu" the CPU's default, "cpu_avx2" and "cpu_one_ray" its
// other paths where they differ from the default, "cuda" the CUDA backend (software filter, the
// CPU's arithmetic). Or why it cannot run here.
inline StatusOr<std::unique_ptr<Backend>> backend_named(const std::string& name) {
  if (name == "cuda") {
    if (!cuda_compiled()) return unavailable("this build has no CUDA backend");
    if (cuda_device_count() == 0) return unavailable("no CUDA device: it runs on the GPU machine");
    return make_backend(BackendKind::kCuda, cuda_software_filter());
  }
  const std::string best = make_cpu_backend()->describe();
  if (name == "cpu") return make_cpu_backend();
  BackendOptions options;
  options.cpu_packets = name == "cpu_avx2" ? CpuPackets::kAvx2 : CpuPackets::kOff;
  auto other = make_cpu_backend(options);
  if (other->describe() == best) {
    return unavailable(name + " is this CPU's default path (" + best + "), tested as cpu");
  }
  if (name == "cpu_avx2" && other->describe().find("AVX2") == std::string::npos) {
    return unavailable("this CPU has no AVX2");
  }
  return StatusOr<std::unique_ptr<Backend>>(std::move(other));
}

// A fixture whose parameter is a render path's name; SetUp skips, saying why, where it cannot
// run. Instantiate with HVC_ON_EVERY_RENDER_PATH(Fixture).
class OnEveryRenderPath : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override {
    auto b = backend_named(GetParam());
    if (!b.ok()) GTEST_SKIP() << b.status().message();
    backend_ = std::move(b).value();
  }
  Backend& backend() { return *backend_; }
  // The backend itself, for a test that hands it on (a server owning its backend).
  std::unique_ptr<Backend> take_backend() { return std::move(backend_); }

 private:
  std::unique_ptr<Backend> backend_;
};

#define HVC_ON_EVERY_RENDER_PATH(Fixture)                                            \
  INSTANTIATE_TEST_SUITE_P(Paths, Fixture,                                           \
                           ::testing::ValuesIn(::hvc::testing::render_path_names()), \
                           [](const auto& path) { return path.param; })

// The backends by name ("cpu", "cuda"), for tests of what every backend does whatever its render
// path: instantiate a fixture of OnEveryRenderPath with HVC_ON_EVERY_BACKEND(Fixture).
inline const std::vector<std::string>& backend_names() {
  static const std::vector<std::string> names{"cpu", "cuda"};
  return names;
}
#define HVC_ON_EVERY_BACKEND(Fixture)                                            \
  INSTANTIATE_TEST_SUITE_P(Backends, Fixture,                                    \
                           ::testing::ValuesIn(::hvc::testing::backend_names()), \
                           [](const auto& path) { return path.param; })

}  // namespace hvc::testing
