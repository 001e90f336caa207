// One pixel of the HyperVolume image, written once for the CPU and the CUDA backends.
//
// 1. The ray meets the grid's box (ray_box.h).
// 2. The balls-and-sticks overlay is sphere traced; its hit, if any, ends the volume integral
//    there, and its shaded surface is composited behind what the volume in front left visible
//    (depth-correct, not painted on top).
// 3. The volume integral is marched with a step given in bohr (the caller converts from voxels),
//    opacity corrected for the step. Empty-space skipping: the transfer function is non-zero
//    only in the band -shell < d < ramp around the surface; where the geometry SDF says the band
//    is farther away (outside, or deep in the hollow interior), the march jumps there in one
//    step. The band is widened by a margin covering the SDF's bounded overestimate.
// 4. Early termination once transmittance falls to the stated threshold.
#pragma once

#include "kernels/hd.h"
#include "kernels/math/vec3.h"
#include "kernels/optics/colour_map.h"
#include "kernels/optics/compositing.h"
#include "kernels/optics/shading.h"
#include "kernels/optics/transfer_function.h"
#include "kernels/render/camera.h"
#include "kernels/render/ray_box.h"
#include "kernels/render/sphere_trace.h"
#include "kernels/render/volume_view.h"

namespace hvc {

struct MarchParams {
  float step = 0.25f;              // bohr, > 0
  float termination = 0.01f;       // stop once transmittance <= this
  bool skip_empty = true;          // sphere trace the geometry SDF through empty space
  float skip_margin = 0.125f;      // bohr added to the TF support (covers the SDF overestimate)
  float trace_epsilon = 0.01f;     // bohr: overlay hits within this of the surface
  bool opacity_correction = true;  // alpha = 1 - exp(-sigma dt); false: sigma dt (for comparison)
  // Where the volumes can show anything, in the geometry grid's index space: the transfer
  // function's band widened by the margin (marched only under skip_empty, since it is empty-space
  // skipping too), and where the overlay lies within trace_epsilon of its surface (traced). Rays
  // missing a box skip that part at no sample. Unbounded unless the frame bounds them
  // (SceneRenderer, from brick value ranges: core/render/value_bricks.h).
  IndexBox band_box;
  IndexBox overlay_box;
};

// The SDF range the march must sample (the transfer function's support widened by the skip
// margin), as distances inside and outside the surface: one definition for the march's skip
// test and the renderer's band box.
struct SkipBand {
  float inside, outside;  // bohr, both >= 0: the band is -inside <= d <= outside
};
HVC_HD inline SkipBand skip_band(const TransferFunctionParams& tf, const MarchParams& m) {
  return {tf_support_inside(tf) + m.skip_margin, tf_support_outside(tf) + m.skip_margin};
}

struct RenderEffects {
  bool single_scattering = false;
  bool shading = true;
  bool highlight = true;
  bool overlay = true;
};

struct AtomPaint {
  Vec3f centre;
  Vec3f colour;
};

struct RenderParams {
  CameraModel camera;
  MarchParams march;
  RenderEffects effects;
  TransferFunctionParams tf;
  ShadingParams shading;
  GradientMethod gradient = GradientMethod::kCentralDifference;
  Vec3f to_light{0, 0, 1};  // unit vector toward the light
  float light_intensity = 1.0f;
  Vec3f background{0.06f, 0.06f, 0.08f};
};

// The frame's volumes, all read through one filter (View is a VolumeViewT).
template <typename ViewT>
struct RenderVolumesT {
  using View = ViewT;
  View geometry;     // SDF of the molecule's surface (required)
  View colour;       // colour field, ESP (required)
  View overlay;      // balls-and-sticks SDF (optional)
  View lighting;     // transmittance toward the light (optional)
  View gradient[3];  // world-space gradient of the geometry SDF per voxel (optional)
  bool lighting_on_geometry_grid = false;  // then read in the march sample's cell
  const AtomPaint* atoms = nullptr;
  int atom_count = 0;
};
using RenderVolumes = RenderVolumesT<VolumeView>;

struct PixelResult {
  Vec3f colour{0, 0, 0};
  float alpha = 0.0f;  // 1 - transmittance left for the background
  int samples = 0;     // trilinear samples taken
};

template <typename Volumes>
HVC_HD inline Vec3f nearest_atom_colour(const Volumes& v, Vec3f p) {
  Vec3f c{0.7f, 0.7f, 0.7f};
  float best = INFINITY;
  for (int i = 0; i < v.atom_count; ++i) {
    const Vec3f d = p - v.atoms[i].centre;
    const float d2 = dot(d, d);
    if (d2 < best) {
      best = d2;
      c = v.atoms[i].colour;
    }
  }
  return c;
}

// The light reaching p: the lighting volume's transmittance under single scattering, else all.
// `cell` is p's cell on the geometry grid where the caller has it (march samples), else null.
template <typename Volumes>
HVC_HD inline float light_at(const RenderParams& rp, const Volumes& v, Vec3f p,
                             const typename Volumes::View::Cell* cell, int& samples) {
  if (!rp.effects.single_scattering || !v.lighting.present()) return rp.light_intensity;
  ++samples;
  const float transmittance = cell != nullptr && v.lighting_on_geometry_grid
                                  ? v.lighting.sample_cell(*cell)
                                  : v.lighting.sample(p);
  return transmittance * rp.light_intensity;
}

// Colour emitted by the volume sample at world position p with SDF value d: index-space u on
// the geometry's grid, which the colour and gradient volumes share, and its cell there.
template <typename Volumes>
HVC_HD inline Vec3f volume_sample_colour(const RenderParams& rp, const Volumes& v, const Ray& ray,
                                         float t, Vec3f p, Vec3f u,
                                         const typename Volumes::View::Cell& cell, float d,
                                         float highlight, int& samples) {
  ++samples;
  const Vec3f base =
      diverging_colour(v.colour.sample_cell(cell), rp.tf.colour_min, rp.tf.colour_max);
  const float light = light_at(rp, v, p, &cell, samples);
  if (!rp.effects.shading) {
    const float k = rp.shading.ambient;
    return base * (k + (1.0f - k) * light);
  }
  Vec3f g;
  if (rp.gradient == GradientMethod::kPrecomputed && v.gradient[0].present()) {
    samples += 3;
    g = {v.gradient[0].sample_cell(cell), v.gradient[1].sample_cell(cell),
         v.gradient[2].sample_cell(cell)};
  } else if (rp.gradient == GradientMethod::kTrilinearAnalytic) {
    samples += 1;
    g = v.geometry.gradient_in_cell(cell);
  } else {
    samples += 6;
    g = v.geometry.gradient_at_index(u, GradientMethod::kCentralDifference);
  }
  const Vec3f n = safe_normal(g, -ray.direction);
  const SurfaceCoefficients k = surface_coefficients(rp.shading, d, rp.tf.shell_thickness,
                                                     highlight, rp.tf.highlight_threshold);
  return blinn_phong(rp.shading, k, base, n, rp.to_light, -ray.direction, light,
                     depth_cue(rp.shading, t));
}

template <typename Volumes>
HVC_HD inline Vec3f overlay_surface_colour(const RenderParams& rp, const Volumes& v, const Ray& ray,
                                           float t, int& samples) {
  const Vec3f p = ray.origin + ray.direction * t;
  const Vec3f base = nearest_atom_colour(v, p);
  // The overlay has no stored gradient: precomputed falls back to central differences.
  const GradientMethod m = rp.gradient == GradientMethod::kPrecomputed
                               ? GradientMethod::kCentralDifference
                               : rp.gradient;
  samples += m == GradientMethod::kCentralDifference ? 6 : 1;
  const Vec3f n = safe_normal(v.overlay.gradient(p, m), -ray.direction);
  const SurfaceCoefficients k{rp.shading.ambient, rp.shading.diffuse, rp.shading.specular};
  return blinn_phong(rp.shading, k, base, n, rp.to_light, -ray.direction,
                     light_at(rp, v, p, nullptr, samples), depth_cue(rp.shading, t));
}

template <typename Volumes>
HVC_HD inline PixelResult render_ray(const RenderParams& rp, const Volumes& v, const Ray& ray) {
  PixelResult out;
  // The march runs in the geometry grid's index space (shared by the colour and gradient
  // volumes): one transform per ray instead of one per sample and volume.
  const Vec3f u_origin = v.geometry.geometry.index_from_world(ray.origin);
  const Vec3f u_direction = v.geometry.geometry.inverse_axes * ray.direction;
  const RaySpan span =
      ray_index_box_span(u_origin, u_direction, grid_index_box(v.geometry.dims), 0.0f);
  if (!span.hit()) {
    out.colour = rp.background;
    return out;
  }
  const RaySpan band =
      rp.march.skip_empty ? clip_span(span, u_origin, u_direction, rp.march.band_box) : span;
  float t = band.t_enter;
  float t_end = band.hit() ? band.t_exit : band.t_enter;
  SurfaceHit surface;
  if (rp.effects.overlay && v.overlay.present()) {
    const RaySpan near = clip_span(span, u_origin, u_direction, rp.march.overlay_box);
    if (near.hit()) {
      surface = sphere_trace(v.overlay, ray, near.t_enter, near.t_exit, rp.march.trace_epsilon);
      out.samples += surface.samples;
      if (surface.hit && surface.t < t_end) t_end = surface.t;
    }
  }
  const SkipBand skip = skip_band(rp.tf, rp.march);
  const float step = rp.march.step;
  const HighlightShape highlight = highlight_shape(rp.tf);
  Accumulator acc;
  while (t < t_end) {
    const Vec3f u = u_origin + u_direction * t;
    const auto cell = v.geometry.cell(u);
    const float d = v.geometry.sample_cell(cell);
    ++out.samples;
    if (rp.march.skip_empty) {
      const float clear =
          d > skip.outside ? d - skip.outside : (-d > skip.inside ? -d - skip.inside : 0.0f);
      if (clear > 0.0f) {
        t += clear > step ? clear : step;
        continue;
      }
    }
    const float segment = t_end - t < step ? t_end - t : step;
    float sigma = tf_extinction(rp.tf, d);
    const float h = rp.effects.highlight ? highlight_coefficient(highlight, d) : 0.0f;
    if (h > rp.tf.highlight_threshold) sigma += rp.tf.surface_extinction * rp.tf.highlight_gain * h;
    const float alpha = rp.march.opacity_correction ? step_opacity(sigma, segment)
                                                    : step_opacity_linear(sigma, segment);
    if (alpha > 0.0f) {
      const Vec3f p = ray.origin + ray.direction * t;
      acc.add(volume_sample_colour(rp, v, ray, t, p, u, cell, d, h, out.samples), alpha);
      if (acc.opaque(rp.march.termination)) break;
    }
    t += step;
  }
  if (surface.hit && !acc.opaque(rp.march.termination)) {
    acc.add(overlay_surface_colour(rp, v, ray, surface.t, out.samples), 1.0f);
  }
  const float transmittance = static_cast<float>(acc.transmittance);
  out.colour = acc.colour() + rp.background * transmittance;
  out.alpha = 1.0f - transmittance;
  return out;
}

template <typename Volumes>
HVC_HD inline PixelResult render_pixel(const RenderParams& rp, const Volumes& v, int x, int y) {
  return render_ray(rp, v, camera_ray(rp.camera, float(x) + 0.5f, float(y) + 0.5f));
}

// Display value of a linear colour channel in [0, 1]: clamped, rounded to 8 bits. NaN -> 0.
HVC_HD inline unsigned char to_unorm8(float c) {
  if (!(c > 0.0f)) return 0;
  if (c >= 1.0f) return 255;
  return static_cast<unsigned char>(c * 255.0f + 0.5f);
}

// Renders pixel (x, y) into the output images (rgb8 always, rgb float where not null); returns
// the trilinear samples it took. Both backends call exactly this per pixel.
template <typename Volumes>
HVC_HD inline int render_pixel_into(const RenderParams& rp, const Volumes& v, int x, int y,
                                    unsigned char* rgb8, float* rgb) {
  const PixelResult r = render_pixel(rp, v, x, y);
  const long long i = (static_cast<long long>(y) * rp.camera.width + x) * 3;
  rgb8[i + 0] = to_unorm8(r.colour.x);
  rgb8[i + 1] = to_unorm8(r.colour.y);
  rgb8[i + 2] = to_unorm8(r.colour.z);
  if (rgb != nullptr) {
    rgb[i + 0] = r.colour.x;
    rgb[i + 1] = r.colour.y;
    rgb[i + 2] = r.colour.z;
  }
  return r.samples;
}

}  // namespace hvc
