// Blinn-Phong shading with depth cueing (Levoy's eq. 4 as the paper uses it):
//   I = c_p k_a + c_p (k_d max(N.L, 0) + k_s max(N.H, 0)^n) L_i / (k_1 + k_2 d)
// with c_p the sample's colour (the specular is tinted by it too), d the sample's perpendicular
// distance from the picture plane over the scene's depth scale, and L_i the light reaching the
// sample (the light's colour and intensity, times the lighting volume's transmittance under
// single scattering). k_a, k_d, k_s and n are set per sample by surface_coefficients: from the
// SDF value (full surface shading at the isosurface, fading into the shell), from the distance to
// the nearest atom where the scene varies them there, and from the highlight band.
#pragma once

#include <cmath>

#include "kernels/hd.h"
#include "kernels/math/lanes.h"
#include "kernels/math/vec3.h"

namespace hvc {

// One set of Blinn-Phong coefficients.
struct PhongCoefficients {
  float ambient = 0.35f;    // k_a
  float diffuse = 0.65f;    // k_d at the surface
  float specular = 0.35f;   // k_s at the surface
  float shininess = 32.0f;  // n
};

struct ShadingParams {
  PhongCoefficients far;  // away from the atoms (everywhere unless near_radius > 0)
  // At an atom's centre; they blend linearly into `far` at near_radius bohr (0: not varied).
  PhongCoefficients near;
  float near_radius = 0.0f;
  float depth_k1 = 1.0f, depth_k2 = 0.6f;  // depth cue 1 / (k_1 + k_2 d)
  float depth_scale = 1.0f;                // bohr per unit of d (the scene's diagonal)
};

template <typename F>
struct SurfaceCoefficientsT {
  F ambient, diffuse, specular, shininess;
  F surface;  // 1 at the isosurface, 0 from the shell's floor on: how much the sample is surface
  // Below this N.H the specular stays under 2^-12, nh^n < 2^-12 for nh < 2^(-12/n): pow is
  // spared there (most samples).
  F glint_cutoff;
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

// The coefficients at a sample `near` of the way from far to an atom's centre (near in [0, 1]:
// 1 - distance / near_radius, clamped; 0 where the scene does not vary them).
template <typename F>
HVC_HD inline SurfaceCoefficientsT<F> phong_at(const ShadingParams& s, F near) {
  const PhongCoefficients &a = s.far, &b = s.near;
  const F shininess = a.shininess + (b.shininess - a.shininess) * near;
  // One exponent for the whole volume unless the scene varies it near the atoms.
  const F cutoff = s.near_radius > 0.0f && b.shininess != a.shininess
                       ? lane_exp2(-12.0f / shininess)
                       : F(std::exp2(-12.0f / a.shininess));
  return {a.ambient + (b.ambient - a.ambient) * near,
          a.diffuse + (b.diffuse - a.diffuse) * near,
          a.specular + (b.specular - a.specular) * near,
          shininess,
          F(1.0f),
          cutoff};
}

// Shading weights from the SDF value: full surface shading at the isosurface, fading into the
// shell (the interior glows with ambient light only); a highlight band above its threshold is
// shaded as a surface with k_d = k_s = o_h.
// The surface weight w itself: 1 at the isosurface, falling linearly to 0 a shell thickness away
// on either side (0 for NaN).
template <typename F>
HVC_HD inline F surface_weight_inverse(F sdf, float inverse_shell) {  // 1 / shell thickness
  const F w = 1.0f - lane_abs(sdf) * inverse_shell;
  return select(w > 0.0f, w, F(0.0f));
}
template <typename F>
HVC_HD inline F surface_weight(F sdf, float shell_thickness) {
  return surface_weight_inverse(sdf, 1.0f / shell_thickness);
}

// The coefficients from a surface weight w in [0, 1] (surface_weight of the sample's SDF, or its
// mean over a pre-integrated segment).
template <typename F>
HVC_HD inline SurfaceCoefficientsT<F> surface_coefficients(const ShadingParams& s, F w, F highlight,
                                                           float highlight_threshold, F near) {
  SurfaceCoefficientsT<F> c = phong_at(s, near);
  c.diffuse = c.diffuse * w;
  c.specular = c.specular * w;
  c.surface = w;
  const auto band = highlight > highlight_threshold;
  c.diffuse = select(band, lane_max(c.diffuse, highlight), c.diffuse);
  c.specular = select(band, lane_max(c.specular, highlight), c.specular);
  return c;
}
template <typename F>
HVC_HD inline SurfaceCoefficientsT<F> surface_coefficients(const ShadingParams& s, F sdf,
                                                           float shell_thickness, F highlight,
                                                           float highlight_threshold, F near) {
  return surface_coefficients(s, surface_weight(sdf, shell_thickness), highlight,
                              highlight_threshold, near);
}

// The depth cue 1 / (k_1 + slope d) with slope = k_2 / depth_scale, made once per frame so that
// a sample divides once.
struct DepthCue {
  float k1 = 1.0f, slope = 0.6f;
};
HVC_HD inline DepthCue depth_cue_of(const ShadingParams& s) {
  return {s.depth_k1, s.depth_k2 / s.depth_scale};
}
// depth: the perpendicular distance from the picture plane, bohr.
template <typename F>
HVC_HD inline F depth_cue(const DepthCue& c, F depth) {
  return 1.0f / (c.k1 + c.slope * depth);
}
template <typename F>
HVC_HD inline F depth_cue(const ShadingParams& s, F depth) {
  return depth_cue(depth_cue_of(s), depth);
}

// n: unit normal; to_light, to_eye: unit vectors from the sample; light: light reaching it (RGB).
template <typename F>
HVC_HD inline Vec3<F> blinn_phong(const SurfaceCoefficientsT<F>& k, Vec3<F> colour, Vec3<F> n,
                                  Vec3f to_light, Vec3<F> to_eye, Vec3<F> light, F cue) {
  // Two-sided: inside the shell the normal may face away from the viewer.
  n = select(dot(n, to_eye) < 0.0f, -n, n);
  const Vec3<F> l = broadcast<F>(to_light);
  const F nl = dot(n, l);
  const Vec3<F> h = safe_normal(l + to_eye, n);
  const F nh = dot(n, h);
  const F diffuse = k.diffuse * select(nl > 0.0f, nl, F(0.0f));
  // pow only where the highlight can reach a visible level.
  const auto glints = (nl > 0.0f) & (nh > k.glint_cutoff);
  F spec = 0.0f;
  if (any(glints)) {
    spec = select(glints, k.specular * lane_pow(select(glints, nh, F(1.0f)), k.shininess), F(0.0f));
  }
  return colour * k.ambient + hadamard(colour, light) * ((diffuse + spec) * cue);
}

}  // namespace hvc
