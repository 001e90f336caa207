// Quality presets: the knobs that trade accuracy for time, bundled. The figures behind each
// choice are in docs/accuracy.md (hvcast-bench accuracy measures them).
#pragma once

#include <string>
#include <string_view>

#include "core/util/status.h"
#include "kernels/render/volume_view.h"

namespace hvc {

enum class QualityPreset { kDraft, kInteractive, kFinal, kReference };

struct QualitySettings {
  float step_voxels = 0.5f;            // ray-march step, in voxels of the scene grid
  float termination = 0.02f;           // early termination transmittance
  bool skip_empty = true;              // SDF sphere tracing through empty space
  float skip_margin_voxels = 0.5f;     // covers the sub-voxel SDF's overestimate (max 0.43 voxel)
  float trace_epsilon_voxels = 0.01f;  // overlay sphere-tracing hit tolerance
  GradientMethod gradient = GradientMethod::kCentralDifference;
  bool opacity_correction = true;
  // Each ray starts a per-pixel fraction of a step late: no rings over the shell at coarse steps.
  bool jitter = false;
  // Each segment between samples takes the transfer function's exact integral over the SDF
  // values it crosses (MarchParams::preintegrate): the rings' energy goes rather than spreads.
  bool preintegrate = false;
};

const char* quality_name(QualityPreset preset);
// "draft", "interactive", "final", "reference"; anything else is an error naming the value.
StatusOr<QualityPreset> parse_quality(std::string_view text);
QualitySettings quality_settings(QualityPreset preset);
// Range checks of hand-set knobs: step in [1e-4, 10] voxels, termination in [0, 1), margins.
Status check_quality_settings(const QualitySettings& q);

}  // namespace hvc
