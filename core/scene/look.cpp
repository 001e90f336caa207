#include "core/scene/look.h"

#include <cmath>
#include <string>

#include "core/util/numbers.h"

namespace hvc {
namespace {

// An optional field in [lo, hi] (open below where lo_open), or its default when unset.
Status read_number(bool has, double value, const std::string& field, double lo, double hi,
                   bool lo_open, float& out) {
  if (!has) return ok_status();
  const bool above = lo_open ? value > lo : value >= lo;
  if (!(std::isfinite(value) && above && value <= hi)) {
    return invalid_argument(field + " must be in " + (lo_open ? "(" : "[") + short_number(lo) +
                            ", " + short_number(hi) + "], is " + short_number(value));
  }
  out = static_cast<float>(value);
  return ok_status();
}

Status read_phong(const hvcast::v1::PhongShading& in, const std::string& where,
                  PhongCoefficients& out) {
  HVC_RETURN_IF_ERROR(
      read_number(in.has_ambient(), in.ambient(), where + ".ambient", 0, 1, false, out.ambient));
  HVC_RETURN_IF_ERROR(
      read_number(in.has_diffuse(), in.diffuse(), where + ".diffuse", 0, 2, false, out.diffuse));
  HVC_RETURN_IF_ERROR(read_number(in.has_specular(), in.specular(), where + ".specular", 0, 2,
                                  false, out.specular));
  return read_number(in.has_shininess(), in.shininess(), where + ".shininess", 1, 1000, false,
                     out.shininess);
}

}  // namespace

void SceneLook::apply_highlight(TransferFunctionParams& tf) const {
  tf.highlight_formula = highlight_formula;
  tf.highlight_base = highlight_base;
  tf.highlight_threshold = highlight_threshold;
  tf.highlight_depth = highlight_depth;
}

StatusOr<SceneLook> scene_look(const hvcast::v1::Look& look, const hvcast::v1::Light& light,
                               float shell_thickness) {
  SceneLook out;
  HVC_RETURN_IF_ERROR(read_phong(look.shading(), "look.shading", out.shading.far));
  // Near the atoms the unset coefficients are the far ones: only what is named varies.
  out.shading.near = out.shading.far;
  HVC_RETURN_IF_ERROR(read_phong(look.near_atoms(), "look.near_atoms", out.shading.near));
  HVC_RETURN_IF_ERROR(read_number(true, look.near_atoms_radius_bohr(),
                                  "look.near_atoms_radius_bohr", 0, 20, false,
                                  out.shading.near_radius));
  HVC_RETURN_IF_ERROR(read_number(look.has_depth_k1(), look.depth_k1(), "look.depth_k1", 0, 100,
                                  true, out.shading.depth_k1));
  HVC_RETURN_IF_ERROR(read_number(look.has_depth_k2(), look.depth_k2(), "look.depth_k2", 0, 100,
                                  false, out.shading.depth_k2));
  HVC_RETURN_IF_ERROR(read_number(look.has_albedo(), look.albedo(), "look.albedo", 0, 1, false,
                                  out.scattering.albedo));
  // |g| -> 1 makes the phase a delta: 0.99 already puts half the light within 8 degrees.
  HVC_RETURN_IF_ERROR(read_number(look.has_phase_g(), look.phase_g(), "look.phase_g", -0.99, 0.99,
                                  false, out.scattering.phase_g));
  switch (look.highlight_formula()) {
    case hvcast::v1::Look::PRINTED:
      out.highlight_formula = HighlightFormula::kPrinted;
      break;
    case hvcast::v1::Look::BANDED:
    case hvcast::v1::Look::HIGHLIGHT_FORMULA_UNSPECIFIED:
      out.highlight_formula = HighlightFormula::kBanded;
      break;
    default:
      return invalid_argument("look.highlight_formula must be BANDED or PRINTED");
  }
  HVC_RETURN_IF_ERROR(read_number(look.has_highlight_base(), look.highlight_base(),
                                  "look.highlight_base", 0, 1, true, out.highlight_base));
  HVC_RETURN_IF_ERROR(read_number(look.has_highlight_threshold(), look.highlight_threshold(),
                                  "look.highlight_threshold", 0, 1, false,
                                  out.highlight_threshold));
  if (look.highlight_depth_bohr() != 0.0) {
    HVC_RETURN_IF_ERROR(read_number(
        true, look.highlight_depth_bohr(),
        "look.highlight_depth_bohr (the shell is " + short_number(shell_thickness) + " bohr thick)",
        0, shell_thickness, true, out.highlight_depth));
  }
  float intensity = 1.0f;
  if (light.intensity() > 0) intensity = static_cast<float>(light.intensity());
  Vec3f colour{1.0f, 1.0f, 1.0f};
  if (light.colour_size() != 0) {
    if (light.colour_size() != 3) {
      return invalid_argument("light.colour needs 3 numbers (linear RGB), has " +
                              std::to_string(light.colour_size()));
    }
    for (int c = 0; c < 3; ++c) {
      HVC_RETURN_IF_ERROR(read_number(true, light.colour(c),
                                      "light.colour[" + std::to_string(c) + "]", 0, 10, false,
                                      colour[c]));
    }
  }
  out.light_radiance = colour * intensity;
  return out;
}

}  // namespace hvc
