// The scene's look (hvcast.v1.Look and the light's colour) as the optical models read it:
// validated once when the scene is compiled, every error naming its field and range.
#pragma once

#include "core/util/status.h"
#include "hvcast/v1/scene.pb.h"
#include "kernels/math/vec3.h"
#include "kernels/optics/scattering.h"
#include "kernels/optics/shading.h"
#include "kernels/optics/transfer_function.h"

namespace hvc {

struct SceneLook {
  ShadingParams shading;  // depth_scale is the frame's, set by the renderer
  ScatteringParams scattering;
  HighlightFormula highlight_formula = HighlightFormula::kBanded;
  float highlight_base = 0.6f, highlight_threshold = 0.5f, highlight_depth = 0.0f;
  Vec3f light_radiance{1.0f, 1.0f, 1.0f};  // the light's colour times its intensity

  // Copies the highlight's settings into the transfer function's parameters.
  void apply_highlight(TransferFunctionParams& tf) const;
};

// shell_thickness: the transfer function's, bohr (the highlight's depth may not exceed it).
StatusOr<SceneLook> scene_look(const hvcast::v1::Look& look, const hvcast::v1::Light& light,
                               float shell_thickness);

}  // namespace hvc
