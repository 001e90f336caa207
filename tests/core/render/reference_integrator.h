// An independent reference for the renderer: the volume integral of the bare transfer function
// (emission-absorption, no shading, scattering, highlight or overlay) in double precision, with a
// fine fixed step, no skipping and no early termination. It is written apart from
// kernels/render/ (its own box test, trilinear reads, extinction and compositing), so that a
// mistake in the renderer's march cannot hide by being shared; only the camera's rays and the
// colour map are the renderer's own. Hard cases compare with it within a stated tolerance, so
// that "stable" means "right", not only "no NaN".
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "core/backend/backend.h"
#include "core/render/render_support.h"
#include "kernels/optics/colour_map.h"
#include "kernels/render/camera.h"

namespace hvc::testing {

// The frame with every effect but the bare integral turned off: what the reference computes.
inline RenderFrame bare_integral(RenderFrame f) {
  f.params.effects = {
      .single_scattering = false, .shading = false, .highlight = false, .overlay = false};
  f.overlay = nullptr;
  f.lighting = nullptr;
  return f;
}

// Trilinear in double at index-space u, clamped to the grid like any reader of it.
inline double reference_trilinear(const NodeVolume& v, const double u[3]) {
  const int n[3] = {v.layout.dims.nx, v.layout.dims.ny, v.layout.dims.nz};
  int i0[3], i1[3];
  double w[3];
  for (int a = 0; a < 3; ++a) {
    const double x = std::clamp(std::isnan(u[a]) ? 0.0 : u[a], 0.0, double(n[a] - 1));
    i0[a] = std::min(static_cast<int>(x), std::max(n[a] - 2, 0));
    i1[a] = std::min(i0[a] + 1, n[a] - 1);
    w[a] = x - i0[a];
  }
  auto at = [&](int i, int j, int k) {
    return double(v.values()[(std::size_t(k) * n[1] + j) * n[0] + i]);
  };
  double s = 0;
  for (int c = 0; c < 8; ++c) {
    const int i = (c & 1) ? i1[0] : i0[0], j = (c & 2) ? i1[1] : i0[1], k = (c & 4) ? i1[2] : i0[2];
    const double wt =
        ((c & 1) ? w[0] : 1 - w[0]) * ((c & 2) ? w[1] : 1 - w[1]) * ((c & 4) ? w[2] : 1 - w[2]);
    s += wt * at(i, j, k);
  }
  return s;
}

// The transfer function's extinction (kernels/optics/transfer_function.h's definition, in
// double): (1 + d/shell)^2 inside the surface, a linear ramp outside, zero beyond both.
inline double reference_extinction(const TransferFunctionParams& tf, double d) {
  if (!(d == d)) return 0.0;
  if (d <= 0) {
    const double w = 1.0 + d / tf.shell_thickness;
    return w > 0 ? tf.surface_extinction * w * w : 0.0;
  }
  const double w = 1.0 - d / tf.outside_ramp;
  return w > 0 ? tf.surface_extinction * w : 0.0;
}

// Pixel (x, y): marched over the whole grid box at step_voxels (of the smallest axis).
inline Vec3d reference_pixel(const RenderFrame& f, int x, int y, double step_voxels) {
  const RenderParams& p = f.params;
  const Ray ray = camera_ray(p.camera, float(x) + 0.5f, float(y) + 0.5f);
  const VolumeLayout& L = f.geometry->layout;
  const Vec3d o = vec_cast<double>(ray.origin), dir = vec_cast<double>(ray.direction);
  // Index space: u = inverse_axes (p - origin).
  double uo[3], ud[3];
  for (int r = 0; r < 3; ++r) {
    uo[r] = ud[r] = 0;
    for (int c = 0; c < 3; ++c) {
      uo[r] += double(L.geometry.inverse_axes.m[r][c]) * (o[c] - double(L.geometry.origin[c]));
      ud[r] += double(L.geometry.inverse_axes.m[r][c]) * dir[c];
    }
  }
  const int n[3] = {L.dims.nx, L.dims.ny, L.dims.nz};
  double t0 = 0, t1 = INFINITY;
  for (int a = 0; a < 3; ++a) {
    if (ud[a] == 0) {
      if (uo[a] < 0 || uo[a] > n[a] - 1) return vec_cast<double>(p.background);
      continue;
    }
    double ta = (0 - uo[a]) / ud[a], tb = (n[a] - 1 - uo[a]) / ud[a];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
  }
  if (!(t0 < t1)) return vec_cast<double>(p.background);
  double voxel = INFINITY;
  for (int a = 0; a < 3; ++a) voxel = std::min(voxel, double(length(L.geometry.axes.col(a))));
  const double h = step_voxels * voxel;
  Vec3d colour{0, 0, 0};
  double transmittance = 1.0;
  for (double t = t0 + 0.5 * h; t < t1; t += h) {
    const double u[3] = {uo[0] + ud[0] * t, uo[1] + ud[1] * t, uo[2] + ud[2] * t};
    const double sigma = reference_extinction(p.tf, reference_trilinear(*f.geometry, u));
    if (sigma <= 0) continue;
    const double alpha = 1.0 - std::exp(-sigma * std::min(h, t1 - t + 0.5 * h));
    const Vec3f c = diverging_colour(float(reference_trilinear(*f.colour, u)), p.tf.colour_min,
                                     p.tf.colour_max);
    colour = colour + vec_cast<double>(c) * (transmittance * alpha);
    transmittance *= 1.0 - alpha;
  }
  return colour + vec_cast<double>(p.background) * transmittance;
}

inline std::vector<float> reference_image(const RenderFrame& f, double step_voxels = 1.0 / 32) {
  const int w = f.params.camera.width, h = f.params.camera.height;
  std::vector<float> rgb(std::size_t(w) * h * 3);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const Vec3d c = reference_pixel(f, x, y, step_voxels);
      for (int k = 0; k < 3; ++k) rgb[(std::size_t(y) * w + x) * 3 + k] = float(c[k]);
    }
  return rgb;
}

// How far a render may lie from the reference: the march's own step (0.5 voxel in the hand-made
// frames, the preset's in the scene's) and early termination (transmittance 0.01 to 0.05 left
// unrendered) bound it; a NaN, a lost segment or a wrong composite exceeds it by far.
struct ReferenceTolerance {
  double rmse = 0.01;  // over the image, [0, 1] units
  double max = 0.1;    // any channel of any pixel
};

// Renders the frame's bare integral on b and compares it with the reference.
inline void expect_near_reference(Backend& b, const RenderFrame& frame, const std::string& what,
                                  ReferenceTolerance tol = {}) {
  const RenderFrame f = bare_integral(frame);
  RenderOutput out;
  const Status s = b.render(f, {.rgb8 = true, .rgb_float = true}, out);
  ASSERT_TRUE(s.ok()) << what << ": " << s.to_string();
  const ImageDifference d = compare_float(out.rgb, reference_image(f), tol.max);
  std::printf("[ measure  ] %s on %s: against the reference RMSE %.5f, max %.4f\n", what.c_str(),
              b.describe().c_str(), d.rmse, d.max);
  EXPECT_LE(d.rmse, tol.rmse) << what << " on " << b.describe();
  EXPECT_LE(d.max, tol.max) << what << " on " << b.describe();
}

}  // namespace hvc::testing
