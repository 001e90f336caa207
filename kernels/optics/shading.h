// Blinn-Phong shading with depth cueing (Levoy's eq. 4 as used by the paper):
//   I = c k_a + c (k_d max(N.L, 0)) L_i / (k_1 + k_2 z) + (k_s max(N.H, 0)^n) L_i / (k_1 + k_2 z)
// with z the eye distance over the scene's depth scale, and L_i the light reaching the sample
// (the lighting volume's transmittance times the light's intensity under single scattering).
// The coefficients k_a, k_d, k_s are set per sample from the SDF value by surface_coefficients.
#pragma once

#include <cmath>

#include "kernels/hd.h"
#include "kernels/math/vec3.h"

namespace hvc {

struct ShadingParams {
  float ambient = 0.35f;   // k_a
  float diffuse = 0.65f;   // k_d at the surface
  float specular = 0.35f;  // k_s at the surface
  float shininess = 32.0f;
  float depth_k1 = 1.0f, depth_k2 = 0.6f;  // depth cue 1 / (k_1 + k_2 z)
  float depth_scale = 1.0f;                // bohr per unit of z (the scene's diagonal)
};

struct SurfaceCoefficients {
  float ambient, diffuse, specular;
};

// Normalised n, or `fallback` where the gradient vanishes or is not finite: a zero gradient must
// never turn into a NaN normal.
HVC_HD inline Vec3f safe_normal(Vec3f g, Vec3f fallback) {
  const float len2 = dot(g, g);
  if (!(len2 > 1e-20f) || !(len2 < 1e30f)) return fallback;
  return g * (1.0f / std::sqrt(len2));
}

// Shading weights from the SDF value: full surface shading at the isosurface, fading into the
// shell (the interior glows with ambient light only); a highlight band above its threshold is
// shaded as a surface with k_d = k_s = o_h.
HVC_HD inline SurfaceCoefficients surface_coefficients(const ShadingParams& s, float sdf,
                                                       float shell_thickness, float highlight,
                                                       float highlight_threshold) {
  float w = 1.0f - std::fabs(sdf) / shell_thickness;
  w = w > 0.0f ? w : 0.0f;
  SurfaceCoefficients c{s.ambient, s.diffuse * w, s.specular * w};
  if (highlight > highlight_threshold) {
    c.diffuse = c.diffuse > highlight ? c.diffuse : highlight;
    c.specular = c.specular > highlight ? c.specular : highlight;
  }
  return c;
}

HVC_HD inline float depth_cue(const ShadingParams& s, float eye_distance) {
  return 1.0f / (s.depth_k1 + s.depth_k2 * eye_distance / s.depth_scale);
}

// n: unit normal; to_light, to_eye: unit vectors from the sample; light: light reaching it.
HVC_HD inline Vec3f blinn_phong(const ShadingParams& s, const SurfaceCoefficients& k, Vec3f colour,
                                Vec3f n, Vec3f to_light, Vec3f to_eye, float light, float cue) {
  // Two-sided: inside the shell the normal may face away from the viewer.
  if (dot(n, to_eye) < 0.0f) n = -n;
  const float nl = dot(n, to_light);
  Vec3f h = to_light + to_eye;
  h = safe_normal(h, n);
  const float nh = dot(n, h);
  const float diffuse = k.diffuse * (nl > 0.0f ? nl : 0.0f);
  // pow only where the highlight can reach a visible level: nh^n < 2^-12 below the cutoff
  // (nh < 2^(-12/n)), which spares most samples a libm call.
  const float cutoff = std::exp2(-12.0f / s.shininess);
  const float spec = nl > 0.0f && nh > cutoff ? k.specular * std::pow(nh, s.shininess) : 0.0f;
  const float lit = light * cue;
  return colour * (k.ambient + diffuse * lit) + Vec3f{1, 1, 1} * (spec * lit);
}

}  // namespace hvc
