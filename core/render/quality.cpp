#include "core/render/quality.h"

#include <cmath>

namespace hvc {

const char* quality_name(QualityPreset preset) {
  switch (preset) {
    case QualityPreset::kDraft:
      return "draft";
    case QualityPreset::kInteractive:
      return "interactive";
    case QualityPreset::kFinal:
      return "final";
    case QualityPreset::kReference:
      return "reference";
  }
  return "?";
}

StatusOr<QualityPreset> parse_quality(std::string_view text) {
  for (QualityPreset p : {QualityPreset::kDraft, QualityPreset::kInteractive, QualityPreset::kFinal,
                          QualityPreset::kReference}) {
    if (text == quality_name(p)) return p;
  }
  return invalid_argument("quality must be draft, interactive, final or reference, not '" +
                          std::string(text) + "'");
}

QualitySettings quality_settings(QualityPreset preset) {
  QualitySettings q;
  switch (preset) {
    // Chosen from the accuracy/time front of hvcast-bench accuracy (docs/accuracy.md).
    // Draft and interactive pre-integrate the transfer function (docs/accuracy.md, "Rings"):
    // interactive at 0.75 voxel leaves 0.47x the error of the jittered point-sampled march at
    // the same step for 9 % more time; draft at 2 voxels a third of the error of the old
    // 1-voxel draft in less time, jittered too, which at that step lowers the rings' energy.
    case QualityPreset::kDraft:
      q.step_voxels = 2.0f;
      q.termination = 0.05f;
      q.gradient = GradientMethod::kTrilinearAnalytic;
      q.preintegrate = true;
      q.jitter = true;
      break;
    case QualityPreset::kInteractive:
      q.step_voxels = 0.75f;
      q.termination = 0.05f;
      q.gradient = GradientMethod::kTrilinearAnalytic;
      q.preintegrate = true;
      break;
    case QualityPreset::kFinal:
      q.step_voxels = 0.25f;
      q.termination = 0.005f;
      // Central differences' image from half their samples (stored per voxel).
      q.gradient = GradientMethod::kPrecomputed;
      break;
    case QualityPreset::kReference:
      // Fine enough that halving the step again changes the image by less than 8-bit rounding
      // (tests/core/render/renderer_test.cpp); no skipping, so nothing rests on the SDF bound.
      q.step_voxels = 0.0625f;
      q.termination = 1e-4f;
      q.skip_empty = false;
      q.trace_epsilon_voxels = 0.01f;
      break;
  }
  return q;
}

Status check_quality_settings(const QualitySettings& q) {
  if (!(q.step_voxels >= 1e-4f && q.step_voxels <= 10.0f)) {
    return invalid_argument("step must lie in [1e-4, 10] voxels, not " +
                            std::to_string(q.step_voxels));
  }
  if (!(q.termination >= 0.0f && q.termination < 1.0f)) {
    return invalid_argument("termination transmittance must lie in [0, 1)");
  }
  if (!(q.skip_margin_voxels >= 0.0f && std::isfinite(q.skip_margin_voxels))) {
    return invalid_argument("skip margin must be >= 0 voxels");
  }
  if (!(q.trace_epsilon_voxels > 0.0f && q.trace_epsilon_voxels <= 1.0f)) {
    return invalid_argument("trace epsilon must lie in (0, 1] voxel");
  }
  return ok_status();
}

}  // namespace hvc
