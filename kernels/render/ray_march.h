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
// Each ray may start a per-pixel fraction of a step late (jitter), which turns the rings a fixed
// step draws over a smooth shell ("wood grain") into fine noise of the same energy; or the
// transfer function may be pre-integrated over each segment between samples (preintegrate),
// which removes most of the rings' energy instead of spreading it.
#pragma once

#include "kernels/hd.h"
#include "kernels/math/lanes.h"
#include "kernels/math/vec3.h"
#include "kernels/optics/colour_map.h"
#include "kernels/optics/compositing.h"
#include "kernels/optics/scattering.h"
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
  bool jitter = false;             // start each ray ray_jitter(x, y, frame) of a step late
  int jitter_frame = 0;            // varies the pattern from frame to frame where wanted
  // Each sample closes the segment from the previous one with its pre-integrated optical depth
  // (tf_segment_extinction) instead of standing for the step after it at its own extinction.
  bool preintegrate = false;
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

// What a frame's samples read that follows from its parameters alone, made once per frame so
// that no sample divides by a parameter or derives a constant again (on the GPU they are kernel
// parameters, read as operands without a register).
struct RenderTerms {
  TransferFunctionTerms tf;  // not a number until derived: such a frame draws nothing
  HighlightShape highlight;
  ColourScale colour;
  DepthCue depth_cue;
};

struct RenderParams {
  CameraModel camera;
  MarchParams march;
  RenderEffects effects;
  TransferFunctionParams tf;
  ShadingParams shading;
  ScatteringParams scattering;
  GradientMethod gradient = GradientMethod::kCentralDifference;
  Vec3f to_light{0, 0, 1};                 // unit vector toward the light
  Vec3f light_radiance{1.0f, 1.0f, 1.0f};  // the light's colour times its intensity
  Vec3f background{0.06f, 0.06f, 0.08f};
  // Derived from the fields above by with_render_terms, which both backends call before the
  // first pixel: a caller sets the parameters, never these.
  RenderTerms terms;
};

// rp with its terms derived from its parameters.
inline RenderParams with_render_terms(RenderParams rp) {
  rp.terms.tf = TransferFunctionTerms(rp.tf);
  rp.terms.highlight = highlight_shape(rp.tf);
  rp.terms.colour = colour_scale(rp.tf.colour_min, rp.tf.colour_max);
  rp.terms.depth_cue = depth_cue_of(rp.shading);
  return rp;
}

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

// Whether the light reaching a sample comes from the lighting volume (single scattering).
template <typename Volumes>
HVC_HD inline bool lighting_on(const RenderParams& rp, const Volumes& v) {
  return rp.effects.single_scattering && v.lighting.present();
}

// The light reaching world position p (RGB): the lighting volume's transmittance under single
// scattering, else all of it. F: float or a packet of lanes.
template <typename Volumes, typename F>
HVC_HD inline Vec3<F> light_at(const RenderParams& rp, const Volumes& v, Vec3<F> p) {
  const Vec3<F> all = broadcast<F>(rp.light_radiance);
  if (!lighting_on(rp, v)) return all;
  return all * v.lighting.sample(p);
}
// The same for a march sample, read in its cell on the geometry grid where the lighting volume
// shares that grid.
template <typename Volumes, typename F, typename Cell>
HVC_HD inline Vec3<F> light_in_cell(const RenderParams& rp, const Volumes& v, Vec3<F> p,
                                    const Cell& cell) {
  const Vec3<F> all = broadcast<F>(rp.light_radiance);
  if (!lighting_on(rp, v)) return all;
  const F transmittance =
      v.lighting_on_geometry_grid ? v.lighting.sample_cell(cell) : v.lighting.sample(p);
  return all * transmittance;
}

// How far p is toward the nearest atom's centre for the shading coefficients: 1 at a centre,
// 0 from near_radius on (and everywhere when the scene does not vary them).
template <typename Volumes, typename F>
HVC_HD inline F near_atom_weight(const RenderParams& rp, const Volumes& v, Vec3<F> p) {
  const float r = rp.shading.near_radius;
  if (!(r > 0.0f) || v.atom_count == 0) return F(0.0f);
  F best(INFINITY);
  for (int i = 0; i < v.atom_count; ++i) {
    const Vec3<F> d = p - broadcast<F>(v.atoms[i].centre);
    best = lane_min(best, dot(d, d));
  }
  const F w = 1.0f - lane_sqrt(best) * (1.0f / r);
  return select(w > 0.0f, w, F(0.0f));
}

// The per-ray constants of the sample colour: the phase of light scattered toward the eye, and
// the perpendicular depth per unit of t (the ray's cosine with the camera's axis).
template <typename F>
struct RayOpticsT {
  F phase;
  F depth_per_t;
};
template <typename F>
HVC_HD inline RayOpticsT<F> ray_optics(const RenderParams& rp, Vec3<F> to_eye) {
  const F cos_theta = -dot(broadcast<F>(rp.to_light), to_eye);  // light's travel . toward eye
  return {
      rp.effects.single_scattering ? henyey_greenstein(rp.scattering.phase_g, cos_theta) : F(1.0f),
      -dot(to_eye, broadcast<F>(rp.camera.forward))};
}

// The gradient a volume sample reads: the one asked for, except precomputed where no stored
// gradient exists (the overlay's, or a frame without them), which is central differences.
HVC_HD inline GradientMethod gradient_read(GradientMethod asked, bool stored) {
  return asked == GradientMethod::kPrecomputed && !stored ? GradientMethod::kCentralDifference
                                                          : asked;
}
// The trilinear samples a gradient method reads.
HVC_HD inline int gradient_cost(GradientMethod m) {
  return m == GradientMethod::kPrecomputed ? 3 : (m == GradientMethod::kTrilinearAnalytic ? 1 : 6);
}

// The trilinear samples a shaded march sample reads besides the geometry SDF: the colour
// field, the light, the gradient.
template <typename Volumes>
HVC_HD inline int volume_sample_cost(const RenderParams& rp, const Volumes& v) {
  const int n = 1 + (lighting_on(rp, v) ? 1 : 0);
  if (!rp.effects.shading) return n;
  return n + gradient_cost(gradient_read(rp.gradient, v.gradient[0].present()));
}

// Radiance leaving the volume sample toward the eye per unit opacity, at world position p with
// surface weight `surface` (shading.h's surface_weight of its SDF value, or the segment's mean
// under pre-integration), seen along to_eye at perpendicular depth `depth`: index-space u on the
// geometry's grid, which the colour and gradient volumes share, and its cell there with the
// geometry's corners (read once for the value and the interpolant's gradient).
//   emission-absorption (eq. 1): c_p, or eq. 4 where shaded;
//   single scattering (eq. 2): c_p k_a plus the in-scattered light (1 - k_a) a p(theta) c_p L_i,
//   with eq. 4's surface terms where shaded, which take over from the in-scattering toward the
//   isosurface (the interface reflects, the shell's medium scatters).
template <typename Volumes, typename F, typename Cell, typename Corners>
HVC_HD inline Vec3<F> volume_sample_colour(const RenderParams& rp, const Volumes& v, Vec3<F> to_eye,
                                           const RayOpticsT<F>& ray, F depth, Vec3<F> p, Vec3<F> u,
                                           const Cell& cell, const Corners& corners, F surface,
                                           F highlight) {
  const Vec3<F> base = diverging_colour(rp.terms.colour, v.colour.sample_cell(cell));
  const bool scattering = rp.effects.single_scattering;
  if (!rp.effects.shading && !scattering) return base;
  const Vec3<F> light = light_in_cell(rp, v, p, cell);
  const SurfaceCoefficientsT<F> k = surface_coefficients(
      rp.shading, surface, highlight, rp.tf.highlight_threshold, near_atom_weight(rp, v, p));
  const Vec3<F> in_scattered =
      scattering ? hadamard(base, light) * ((1.0f - k.ambient) * (rp.scattering.albedo * ray.phase))
                 : Vec3<F>{F(0.0f), F(0.0f), F(0.0f)};
  if (!rp.effects.shading) return base * k.ambient + in_scattered;
  Vec3<F> g;
  if (rp.gradient == GradientMethod::kPrecomputed && v.gradient[0].present()) {
    g = {v.gradient[0].sample_cell(cell), v.gradient[1].sample_cell(cell),
         v.gradient[2].sample_cell(cell)};
  } else if (rp.gradient == GradientMethod::kTrilinearAnalytic) {
    g = v.geometry.gradient_in_cell(cell, corners);
  } else {
    g = v.geometry.gradient_at_index(u, GradientMethod::kCentralDifference);
  }
  const Vec3<F> n = safe_normal(g, to_eye);
  return blinn_phong(k, base, n, rp.to_light, to_eye, light, depth_cue(rp.terms.depth_cue, depth)) +
         in_scattered;
}

template <typename Volumes>
HVC_HD inline Vec3f overlay_surface_colour(const RenderParams& rp, const Volumes& v, const Ray& ray,
                                           float t, int& samples) {
  const Vec3f p = ray.origin + ray.direction * t;
  const Vec3f base = nearest_atom_colour(v, p);
  // The overlay has no stored gradient: precomputed falls back to central differences.
  const GradientMethod m = gradient_read(rp.gradient, false);
  samples += gradient_cost(m) + (lighting_on(rp, v) ? 1 : 0);
  const Vec3f n = safe_normal(v.overlay.gradient(p, m), -ray.direction);
  const SurfaceCoefficients k = phong_at(rp.shading, near_atom_weight(rp, v, p));
  const float depth = t * dot(ray.direction, rp.camera.forward);
  return blinn_phong(k, base, n, rp.to_light, -ray.direction, light_at(rp, v, p),
                     depth_cue(rp.terms.depth_cue, depth));
}

// The jitter of pixel (x, y) in [0, 1): interleaved gradient noise (Jimenez 2014), whose
// neighbouring pixels differ by large steps, so the rings become fine noise rather than blotches.
// In double, so that the host and the device agree to far below a step's resolution.
HVC_HD inline float ray_jitter(int x, int y, int frame) {
  const double shift = 5.588238 * double(frame & 63);  // the pattern moves along the diagonal
  const double fx = double(x) + shift, fy = double(y) + shift;
  const double inner = 0.06711056 * fx + 0.00583715 * fy;
  const double outer = 52.9829189 * (inner - std::floor(inner));
  return static_cast<float>(outer - std::floor(outer));
}

// A ray's part before the volume integral: where it meets the grid (in the geometry grid's
// index space, shared by the colour and gradient volumes: one transform per ray instead of one
// per sample and volume), the stretch to march, and the overlay's surface, sphere traced.
struct RaySetup {
  bool hit = false;  // the ray meets the grid's box
  Vec3f u_origin, u_direction;
  float t = 0.0f, t_end = 0.0f;  // the march, ending at the overlay's surface where it is nearer
  float jitter = 0.0f;           // the fraction of a step each landing in the band is delayed by
  SurfaceHit surface;
  int samples = 0;
};

template <typename Volumes>
HVC_HD inline RaySetup setup_ray(const RenderParams& rp, const Volumes& v, const Ray& ray, int x,
                                 int y) {
  RaySetup s;
  s.u_origin = v.geometry.geometry.index_from_world(ray.origin);
  s.u_direction = v.geometry.geometry.inverse_axes * ray.direction;
  const RaySpan span =
      ray_index_box_span(s.u_origin, s.u_direction, grid_index_box(v.geometry.dims), 0.0f);
  if (!span.hit()) return s;
  s.hit = true;
  const RaySpan band =
      rp.march.skip_empty ? clip_span(span, s.u_origin, s.u_direction, rp.march.band_box) : span;
  s.t = band.t_enter;
  s.t_end = band.hit() ? band.t_exit : band.t_enter;
  if (rp.march.jitter) {
    s.jitter = ray_jitter(x, y, rp.march.jitter_frame);
    s.t += rp.march.step * s.jitter;
  }
  if (rp.effects.overlay && v.overlay.present()) {
    const RaySpan near = clip_span(span, s.u_origin, s.u_direction, rp.march.overlay_box);
    if (near.hit()) {
      s.surface = sphere_trace(v.overlay, ray, near.t_enter, near.t_exit, rp.march.trace_epsilon);
      s.samples += s.surface.samples;
      if (s.surface.hit && s.surface.t < s.t_end) s.t_end = s.surface.t;
    }
  }
  return s;
}

// The colour of a volume sample at t along the ray whose SDF value d is known: its cell read
// again (pre-integration's front end of a segment whose back end is the sample being shaded).
template <typename Volumes, typename F>
HVC_HD inline Vec3<F> sample_colour_at(const RenderParams& rp, const Volumes& v, Vec3<F> to_eye,
                                       const RayOpticsT<F>& optics, Vec3<F> origin,
                                       Vec3<F> direction, Vec3<F> u_origin, Vec3<F> u_direction,
                                       F t, F d, F surface, const HighlightShape& highlight) {
  const Vec3<F> u = u_origin + u_direction * t;
  const auto cell = v.geometry.cell(u);
  const auto corners = v.geometry.corners(cell);
  const F h = rp.effects.highlight ? highlight_coefficient(highlight, d) : F(0.0f);
  return volume_sample_colour(rp, v, to_eye, optics, t * optics.depth_per_t, origin + direction * t,
                              u, cell, corners, surface, h);
}

// The optical depth a marched sample adds under pre-integration: the segment of one step
// behind it, whose SDF runs from d_prev to d, and, for the ray's last sample, the `tail` up to
// the march's end at the sample's own extinction `sigma`.
template <typename F>
HVC_HD inline F preintegrated_depth(const RenderParams& rp, const HighlightShape& highlight,
                                    F d_prev, F d, F sigma, F tail) {
  const F mean = rp.effects.highlight
                     ? highlighted_segment_extinction(rp.terms.tf, highlight, d_prev, d)
                     : tf_segment_extinction(rp.terms.tf, d_prev, d);
  return mean * rp.march.step + sigma * tail;
}

// The volume integral along rays from t to t_end, in the geometry grid's index space (u =
// u_origin + u_direction t), front to back into acc, counting each lane's samples. Written once
// for F = float (one ray) and for a packet of rays in SIMD lanes; lanes finish independently.
// Empty-space skipping jumps a lane to the band where the SDF says it is farther than a step,
// and `jitter` of a step beyond: a skip lands on a level set of the SDF, so without it every
// ray's samples would sit at the same depths under the surface and draw rings along the shell.
// Under pre-integration a sample about to skip still closes the segment behind it (the shell's
// outer ramp lies just inside the skip band), and the first sample after a landing or the ray's
// entry reads the SDF one step back to open its segment.
template <typename Volumes, typename F>
HVC_HD inline void march_volume(const RenderParams& rp, const Volumes& v, Vec3<F> to_eye,
                                Vec3<F> origin, Vec3<F> direction, Vec3<F> u_origin,
                                Vec3<F> u_direction, F t, F t_end, F jitter, AccumulatorT<F>& acc,
                                lane_int_t<F>& samples) {
  using Mask = lane_mask_t<F>;
  using Int = lane_int_t<F>;
  const SkipBand skip = skip_band(rp.tf, rp.march);
  const float step = rp.march.step;
  const bool preintegrate = rp.march.preintegrate;
  const HighlightShape& highlight = rp.terms.highlight;
  const int shade_cost = volume_sample_cost(rp, v);
  const RayOpticsT<F> optics = ray_optics(rp, to_eye);
  Mask live = t < t_end;
  Mask have_prev{};  // pre-integration: d_prev holds the SDF one step back
  F d_prev(0.0f);
  Mask have_colour{};  // and c_prev the colour there
  Vec3<F> c_prev{F(0.0f), F(0.0f), F(0.0f)};
  while (any(live)) {
    const Vec3<F> u = u_origin + u_direction * t;
    const auto cell = v.geometry.cell(u);
    const auto corners = v.geometry.corners(cell);  // again for the gradient, where shaded
    const F d = v.geometry.sample_corners(cell, corners);
    samples = samples + select(live, Int(1), Int(0));
    Mask skipping{};
    F clear(0.0f);
    if (rp.march.skip_empty) {
      clear = select(d > skip.outside, d - skip.outside,
                     select(-d > skip.inside, -d - skip.inside, F(0.0f)));
      skipping = live & (clear > 0.0f);
    }
    const Mask marching = preintegrate ? live & (have_prev | !skipping) : live & !skipping;
    Mask shaded{};
    if (any(marching)) {
      F sigma = tf_extinction(rp.terms.tf, d);
      const F h = rp.effects.highlight ? highlight_coefficient(highlight, d) : F(0.0f);
      if (rp.effects.highlight) sigma = highlighted_extinction(rp.terms.tf, sigma, d, h);
      F alpha, tau(0.0f);
      if (preintegrate) {
        const Mask fresh = marching & !have_prev;
        if (any(fresh)) {
          d_prev = select(fresh, v.geometry.sample_index(u - u_direction * F(step)), d_prev);
          samples = samples + select(fresh, Int(1), Int(0));
        }
        const Mask last = (t + step > t_end) & !skipping;  // the stretch to t_end is in the band
        const F tail = select(last, t_end - t, F(0.0f));
        tau = preintegrated_depth(rp, highlight, d_prev, d, sigma, tail);
        alpha = rp.march.opacity_correction ? step_opacity(tau, F(1.0f))
                                            : step_opacity_linear(tau, F(1.0f));
      } else {
        const F segment = lane_min(t_end - t, F(step));
        alpha = rp.march.opacity_correction ? step_opacity(sigma, segment)
                                            : step_opacity_linear(sigma, segment);
      }
      alpha = select(marching, alpha, F(0.0f));
      shaded = alpha > 0.0f;
      if (any(shaded)) {
        const Vec3<F> p = origin + direction * t;
        // The shading's surface weight: the segment's under pre-integration (without the
        // highlight, whose bands set their own), else the sample's.
        const F surface = preintegrate && !rp.effects.highlight
                              ? tf_segment_surface_weight(rp.terms.tf, d_prev, d)
                              : tf_surface_weight(rp.terms.tf, d);
        Vec3<F> c = volume_sample_colour(rp, v, to_eye, optics, t * optics.depth_per_t, p, u, cell,
                                         corners, surface, h);
        samples = samples + select(shaded, Int(shade_cost), Int(0));
        if (preintegrate) {
          // The segment's colour: its ends' interpolated at where its light comes from
          // (segment_light_centroid), the front end's computed here where the sample before
          // was not shaded.
          const Mask opening = shaded & !have_colour;
          if (any(opening)) {
            c_prev = select(opening,
                            sample_colour_at(rp, v, to_eye, optics, origin, direction, u_origin,
                                             u_direction, t - step, d_prev, surface, highlight),
                            c_prev);
            samples = samples + select(opening, Int(shade_cost + 1), Int(0));
          }
          const Vec3<F> back = c;
          c = c_prev + (c - c_prev) * segment_light_centroid(tau);
          c_prev = back;
        }
        acc.add(select(shaded, c, Vec3<F>{F(0.0f), F(0.0f), F(0.0f)}), alpha);
      }
    }
    have_colour = shaded & !skipping;
    t = select(skipping, t + lane_max(clear + jitter * step, F(step)), select(live, t + step, t));
    d_prev = d;
    have_prev = live & !skipping;
    live = live & (t < t_end) & !acc.opaque(rp.march.termination);
  }
}

// A ray's part after the volume integral: the overlay's surface behind what the volume left
// visible, then the background.
template <typename Volumes>
HVC_HD inline PixelResult finish_ray(const RenderParams& rp, const Volumes& v, const Ray& ray,
                                     const RaySetup& s, Accumulator acc, int samples) {
  PixelResult out;
  if (s.surface.hit && !acc.opaque(rp.march.termination)) {
    acc.add(overlay_surface_colour(rp, v, ray, s.surface.t, samples), 1.0f);
  }
  const float transmittance = static_cast<float>(acc.transmittance);
  out.colour = acc.colour() + rp.background * transmittance;
  out.alpha = 1.0f - transmittance;
  out.samples = samples;
  return out;
}

template <typename Volumes>
HVC_HD inline PixelResult render_ray(const RenderParams& rp, const Volumes& v, const Ray& ray,
                                     int x, int y) {
  const RaySetup s = setup_ray(rp, v, ray, x, y);
  if (!s.hit) {
    PixelResult out;
    out.colour = rp.background;
    return out;
  }
  Accumulator acc;
  int samples = s.samples;
  march_volume(rp, v, -ray.direction, ray.origin, ray.direction, s.u_origin, s.u_direction, s.t,
               s.t_end, s.jitter, acc, samples);
  return finish_ray(rp, v, ray, s, acc, samples);
}

template <typename Volumes>
HVC_HD inline PixelResult render_pixel(const RenderParams& rp, const Volumes& v, int x, int y) {
  return render_ray(rp, v, camera_ray(rp.camera, float(x) + 0.5f, float(y) + 0.5f), x, y);
}

// Display value of a linear colour channel in [0, 1]: clamped, rounded to 8 bits. NaN -> 0.
HVC_HD inline unsigned char to_unorm8(float c) {
  if (!(c > 0.0f)) return 0;
  if (c >= 1.0f) return 255;
  return static_cast<unsigned char>(c * 255.0f + 0.5f);
}

// Stores pixel (x, y) of the result into the output images (rgb8 always, rgb float where not
// null).
HVC_HD inline void store_pixel(const PixelResult& r, int width, int x, int y, unsigned char* rgb8,
                               float* rgb) {
  const long long i = (static_cast<long long>(y) * width + x) * 3;
  rgb8[i + 0] = to_unorm8(r.colour.x);
  rgb8[i + 1] = to_unorm8(r.colour.y);
  rgb8[i + 2] = to_unorm8(r.colour.z);
  if (rgb != nullptr) {
    rgb[i + 0] = r.colour.x;
    rgb[i + 1] = r.colour.y;
    rgb[i + 2] = r.colour.z;
  }
}

// Renders pixel (x, y) into the output images; returns the trilinear samples it took. Both
// backends call exactly this per pixel (the CPU's packet path, core/backend/packet/, the same
// steps for 16 pixels at once).
template <typename Volumes>
HVC_HD inline int render_pixel_into(const RenderParams& rp, const Volumes& v, int x, int y,
                                    unsigned char* rgb8, float* rgb) {
  const PixelResult r = render_pixel(rp, v, x, y);
  store_pixel(r, rp.camera.width, x, y, rgb8, rgb);
  return r.samples;
}

}  // namespace hvc
