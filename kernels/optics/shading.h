// Blinn-Phong shading with depth cueing (Levoy's eq. 4 as used by the paper):
//   I = c k_a + c (k_d max(N.L, 0)) L_i / (k_1 + k_2 z) + (k_s max(N.H, 0)^n) L_i / (k_1 + k_2 z)
// with z the eye distance over the scene's depth scale, and L_i the light reaching the sample
// (the lighting volume's transmittance times the light's intensity under single scattering).
// The coefficients k_a, k_d, k_s are set per sample from the SDF value by surface_coefficients.
#pragma once

#include <cmath>

#include "kernels/hd.h"
#include "kernels/math/lanes.h"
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

template <typename F>
struct SurfaceCoefficientsT {
  F ambient, diffuse, specular;
};
using SurfaceCoefficients = SurfaceCoefficientsT<float>;

// Normalised n, or `fallback` where the gradient vanishes or is not finite: a zero gradient must
// never turn into a NaN normal.
// F: float, or a packet of lanes (kernels/math/lanes.h).
template <typename F>
HVC_HD inline Vec3<F> safe_normal(Vec3<F> g, Vec3<F> fallback) {
  const F len2 = dot(g, g);
  const auto finite = (len2 > 1e-20f) & (len2 < 1e30f);
  if (!any(finite)) return fallback;
  return select(finite, g * (1.0f / lane_sqrt(select(finite, len2, F(1.0f)))), fallback);
}

// Shading weights from the SDF value: full surface shading at the isosurface, fading into the
// shell (the interior glows with ambient light only); a highlight band above its threshold is
// shaded as a surface with k_d = k_s = o_h.
template <typename F>
HVC_HD inline SurfaceCoefficientsT<F> surface_coefficients(const ShadingParams& s, F sdf,
                                                           float shell_thickness, F highlight,
                                                           float highlight_threshold) {
  F w = 1.0f - lane_abs(sdf) / shell_thickness;
  w = select(w > 0.0f, w, F(0.0f));
  SurfaceCoefficientsT<F> c{F(s.ambient), s.diffuse * w, s.specular * w};
  const auto band = highlight > highlight_threshold;
  c.diffuse = select(band, lane_max(c.diffuse, highlight), c.diffuse);
  c.specular = select(band, lane_max(c.specular, highlight), c.specular);
  return c;
}

template <typename F>
HVC_HD inline F depth_cue(const ShadingParams& s, F eye_distance) {
  return 1.0f / (s.depth_k1 + s.depth_k2 * eye_distance / s.depth_scale);
}

// n: unit normal; to_light, to_eye: unit vectors from the sample; light: light reaching it.
template <typename F>
HVC_HD inline Vec3<F> blinn_phong(const ShadingParams& s, const SurfaceCoefficientsT<F>& k,
                                  Vec3<F> colour, Vec3<F> n, Vec3f to_light, Vec3<F> to_eye,
                                  F light, F cue) {
  // Two-sided: inside the shell the normal may face away from the viewer.
  n = select(dot(n, to_eye) < 0.0f, -n, n);
  const Vec3<F> l = broadcast<F>(to_light);
  const F nl = dot(n, l);
  const Vec3<F> h = safe_normal(l + to_eye, n);
  const F nh = dot(n, h);
  const F diffuse = k.diffuse * select(nl > 0.0f, nl, F(0.0f));
  // pow only where the highlight can reach a visible level: nh^n < 2^-12 below the cutoff
  // (nh < 2^(-12/n)), which spares most samples a libm call.
  const float cutoff = std::exp2(-12.0f / s.shininess);
  const auto glints = (nl > 0.0f) & (nh > cutoff);
  F spec = 0.0f;
  if (any(glints)) {
    spec = select(glints, k.specular * lane_pow(select(glints, nh, F(1.0f)), s.shininess), F(0.0f));
  }
  const F lit = light * cue;
  const F grey = spec * lit;
  return colour * (k.ambient + diffuse * lit) + Vec3<F>{grey, grey, grey};
}

}  // namespace hvc
