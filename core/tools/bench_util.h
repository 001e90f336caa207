// Timing helpers shared by the hvcast-bench subcommands: medians of repeated runs with min/max.
#pragma once

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <memory>
#include <vector>

#include "core/backend/backend.h"
#include "core/util/status.h"
#include "hvcast/v1/scene.pb.h"

namespace hvc::bench {

// Every optical effect on (single scattering, shading, the highlight, balls and sticks): what the
// benchmarks measure, whatever a scene's own defaults turn off.
inline hvcast::v1::Effects all_effects() {
  hvcast::v1::Effects fx;
  fx.set_optical_model(hvcast::v1::Effects::SINGLE_SCATTERING);
  fx.set_shading(true);
  fx.set_isosurface_highlight(true);
  fx.set_balls_and_sticks(true);
  return fx;
}

struct Timing {
  double median = 0, min = 0, max = 0;
};

inline Timing summarise(std::vector<double> v) {
  if (v.empty()) return {};
  std::sort(v.begin(), v.end());
  return {v[v.size() / 2], v.front(), v.back()};
}

inline double now_ms() {
  return std::chrono::duration<double, std::milli>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

// Ends the benchmark with the error: a benchmark that cannot run has nothing to print.
inline void exit_on_error(const Status& s, const char* what) {
  if (s.ok()) return;
  std::fprintf(stderr, "hvcast-bench: %s: %s\n", what, s.to_string().c_str());
  std::exit(1);
}

// The CUDA backend with `options` (a variant measured beside the default), or the benchmark ends
// saying which (`what`) could not be made.
inline std::unique_ptr<Backend> make_cuda_variant(const BackendOptions& options, const char* what) {
  auto backend = make_backend(BackendKind::kCuda, options);
  exit_on_error(backend.status(), what);
  return std::move(backend).value();
}

// The CUDA backend reading node volumes through the software trilinear filter (float weights)
// over global memory: measured beside the default hardware-filtered textures by the render and
// accuracy benchmarks.
inline std::unique_ptr<Backend> make_software_filter_cuda_backend() {
  BackendOptions software;
  software.cuda_textures = false;
  return make_cuda_variant(software, "software-filter CUDA backend");
}

}  // namespace hvc::bench
