// Light transmittance toward a directional light, by one sweep of slices across the volume.
// The sweep runs along the index axis on which the light travels fastest; each voxel reads the
// previous slice where its ray toward the light crosses it (bilinear), so any light direction costs
// one pass over the volume, as an axis-aligned sweep does, instead of a shadow ray per voxel.
//   T(x) = T(x + du) * exp(-(sigma(x) + sigma(x + du)) / 2 * |du|_world)
#pragma once

#include <cmath>
#include <cstddef>

#include "kernels/field/grid_geometry.h"
#include "kernels/field/grid_index.h"
#include "kernels/field/trilinear.h"
#include "kernels/hd.h"

namespace hvc {

struct LightSweep {
  int axis = 0;              // the index axis swept along
  int first_slice = 0;       // the slice the light enters through
  int step = 1;              // +1 or -1: direction of the sweep in slices
  Vec3f du{};                // index-space step toward the light (du[axis] = -step)
  float step_length = 0.0f;  // |du| in world units, bohr
};

HVC_HD inline VoxelCoord sweep_voxel(const LightSweep& s, int slice, int a, int b) {
  if (s.axis == 0) return {slice, a, b};
  if (s.axis == 1) return {a, slice, b};
  return {a, b, slice};
}
// The index axes a and b of a slice (the two the sweep does not run along, in order).
HVC_HD inline int sweep_axis_a(const LightSweep& s) { return s.axis == 0 ? 1 : 0; }
HVC_HD inline int sweep_axis_b(const LightSweep& s) { return s.axis == 2 ? 1 : 2; }

// A bilinear cell within one slice: corners (a0, b0) and (a0 + da, b0 + db) (d* 0 on one-point
// axes), weights in [0, 1]; positions are clamped to the slice as trilinear_cell clamps.
struct SliceCell {
  int a0, b0, da, db;
  float wa, wb;
};

HVC_HD inline void slice_cell_axis(float u, int n, int& i0, int& step, float& w) {
  const float hi = float(n - 1);
  const float x = u > 0.0f ? (u < hi ? u : hi) : 0.0f;  // NaN lands on 0
  i0 = static_cast<int>(x);
  if (i0 > n - 2) i0 = n > 1 ? n - 2 : 0;
  w = x - float(i0);
  // At weight 0 the upper corner is not read: a step of exactly one voxel (a 45-degree light)
  // then reads no further than one voxel away, which the tiles' halo relies on.
  step = n > 1 && w > 0.0f ? 1 : 0;
}

HVC_HD inline SliceCell slice_cell(GridDims d, const LightSweep& s, Vec3f u) {
  SliceCell c;
  slice_cell_axis(u[sweep_axis_a(s)], d[sweep_axis_a(s)], c.a0, c.da, c.wa);
  slice_cell_axis(u[sweep_axis_b(s)], d[sweep_axis_b(s)], c.b0, c.db, c.wb);
  return c;
}

// The interpolated value in cell c of a slice read by at(a, b).
template <typename At>
HVC_HD inline float slice_bilinear(const SliceCell& c, const At& at) {
  const float v00 = at(c.a0, c.b0), v10 = at(c.a0 + c.da, c.b0);
  const float v01 = at(c.a0, c.b0 + c.db), v11 = at(c.a0 + c.da, c.b0 + c.db);
  const float c0 = v00 + (v10 - v00) * c.wa;
  const float c1 = v01 + (v11 - v01) * c.wa;
  return c0 + (c1 - c0) * c.wb;
}

// What voxel (a, b)'s step toward the light reads, the same in every slice after the first: the
// step along the sweep axis lands on the previous slice, inside the grid, so only a and b decide
// whether it leaves through a side and where in the previous slice it lands.
struct SweepStep {
  float inside = 1.0f;  // the fraction of the step inside the grid; < 1: the light enters there
  SliceCell cell{};     // where it lands in the previous slice
};

HVC_HD inline SweepStep sweep_step_toward_light(GridDims d, const LightSweep& s, int a, int b) {
  const int axes[2] = {sweep_axis_a(s), sweep_axis_b(s)};
  const float xs[2] = {float(a), float(b)};
  Vec3f u{};
  SweepStep step;
  // Where the step toward the light leaves the grid through a side, the light enters there:
  // only the fraction of the step inside the grid attenuates it.
  for (int n = 0; n < 2; ++n) {
    const int axis = axes[n];
    const float x = xs[n], hi = float(d[axis] - 1);
    u[axis] = x + s.du[axis];
    if (u[axis] < 0.0f) step.inside = fminf(step.inside, x / -s.du[axis]);
    if (u[axis] > hi) step.inside = fminf(step.inside, (hi - x) / s.du[axis]);
  }
  step.cell = slice_cell(d, s, u);
  return step;
}

// The transmittance at a voxel after the first slice, given its extinction and its step toward
// the light, where prev_t(a, b) and prev_sigma(a, b) read the previous slice's (the one toward the
// light). Only that slice is read, never the one being made, so the voxels of a slice are
// independent and any schedule over them (a slice per launch, or tiles of several slices,
// SweepTile below) gives the same values.
template <typename PrevT, typename PrevSigma>
HVC_HD inline float light_sweep_from(float sigma_here, const SweepStep& step, float step_length,
                                     const PrevT& prev_t, const PrevSigma& prev_sigma) {
  if (step.inside < 1.0f) return std::exp(-sigma_here * step.inside * step_length);
  const float t_prev = slice_bilinear(step.cell, prev_t);
  const float s_prev = slice_bilinear(step.cell, prev_sigma);
  const float tau = 0.5f * (sigma_here + s_prev) * step_length;
  return t_prev * std::exp(-tau);
}

// The transmittance at voxel (a, b) of slice `slice` (the first slice: 1).
template <typename PrevT, typename PrevSigma>
HVC_HD inline float light_sweep_value(float sigma_here, GridDims d, const LightSweep& s, int slice,
                                      int a, int b, const PrevT& prev_t,
                                      const PrevSigma& prev_sigma) {
  if (slice == s.first_slice) return 1.0f;
  return light_sweep_from(sigma_here, sweep_step_toward_light(d, s, a, b), s.step_length, prev_t,
                          prev_sigma);
}

// A volume's voxel (a, b) of slice `slice`, x fastest.
HVC_HD inline std::size_t sweep_index(GridDims d, const LightSweep& s, int slice, int a, int b) {
  const VoxelCoord v = sweep_voxel(s, slice, a, b);
  return voxel_index(d, v.i, v.j, v.k);
}

// One voxel of slice `slice` of the whole volume, reading the previous slice there; (a, b)
// index the two other axes in order.
HVC_HD inline void light_sweep_voxel(const float* sigma, float* transmittance, GridDims d,
                                     const LightSweep& s, int slice, int a, int b) {
  const int prev = slice - s.step;
  const std::size_t here = sweep_index(d, s, slice, a, b);
  transmittance[here] = light_sweep_value(
      sigma[here], d, s, slice, a, b,
      [&](int pa, int pb) { return transmittance[sweep_index(d, s, prev, pa, pb)]; },
      [&](int pa, int pb) { return sigma[sweep_index(d, s, prev, pa, pb)]; });
}

// Several slices per launch, by tiles (a GPU's schedule: a launch per slice leaves the device
// mostly idle between slices). A voxel reads the previous slice at most one voxel away along a
// and b, and only on the side its step toward the light leans to, so a tile of the slice plus a
// halo of `slices` voxels on that side, made again slice by slice in local memory, holds every
// voxel the tile's own voxels need for that many slices: the region's valid part shrinks by one
// voxel per slice on the halo's side where that is not the grid's border. An axis the light does
// not lean along needs no halo (a light along a grid axis: the tile alone), except one voxel below
// a tile at the grid's upper border, where the bilinear cell is clamped to end and its lower
// corner is read at weight 0.
struct SweepTile {
  int a0, b0, na, nb;      // the tile's first voxel along a and b, and its extent
  int ra0, rb0, rna, rnb;  // its region: first voxel and extent, the halo clipped to the slice
};

// The halo below and above a tile [t0, t0 + tile) of an axis of n voxels, for `slices` slices,
// where the step toward the light moves by g voxels along that axis.
HVC_HD inline void sweep_halo(float g, int slices, int t0, int tile, int n, int& below,
                              int& above) {
  below = g < 0.0f ? slices : (g == 0.0f && t0 + tile >= n ? 1 : 0);
  above = g > 0.0f ? slices : 0;
}

// The most voxels a tile's region spans along an axis where the step toward the light moves by
// g voxels: sweep_halo's halo for a tile at the grid's upper border, where it is largest.
HVC_HD inline int sweep_region_extent(float g, int tile, int slices) {
  int below = 0, above = 0;
  sweep_halo(g, slices, 0, tile, tile, below, above);
  return tile + below + above;
}

HVC_HD inline SweepTile sweep_tile(const LightSweep& s, int a0, int b0, int tile_a, int tile_b,
                                   int slices, int na, int nb) {
  SweepTile t;
  t.a0 = a0;
  t.b0 = b0;
  t.na = tile_a;
  t.nb = tile_b;
  int a_below = 0, a_above = 0, b_below = 0, b_above = 0;
  sweep_halo(s.du[sweep_axis_a(s)], slices, a0, tile_a, na, a_below, a_above);
  sweep_halo(s.du[sweep_axis_b(s)], slices, b0, tile_b, nb, b_below, b_above);
  t.ra0 = a0 - a_below > 0 ? a0 - a_below : 0;
  t.rb0 = b0 - b_below > 0 ? b0 - b_below : 0;
  const int ra1 = a0 + tile_a + a_above < na ? a0 + tile_a + a_above : na;
  const int rb1 = b0 + tile_b + b_above < nb ? b0 + tile_b + b_above : nb;
  t.rna = ra1 - t.ra0;
  t.rnb = rb1 - t.rb0;
  return t;
}

// Region voxel c's index in the volume at slice `slice` (c runs over the region, x fastest).
HVC_HD inline std::size_t sweep_region_index(GridDims d, const LightSweep& s, const SweepTile& t,
                                             int slice, int c) {
  return sweep_index(d, s, slice, t.ra0 + c % t.rna, t.rb0 + c / t.rna);
}

// Region voxel c of a tile, the same in every slice of a launch: where it is, whether it is one
// of the tile's own (stored in the volume) and its step toward the light. A GPU thread makes it
// once per launch and then only sweep_tile_value per slice.
struct SweepTileVoxel {
  int a = 0, b = 0;
  bool own = false;
  SweepStep step;
};

HVC_HD inline SweepTileVoxel sweep_tile_voxel(GridDims d, const LightSweep& s, const SweepTile& t,
                                              int c) {
  SweepTileVoxel v;
  v.a = t.ra0 + c % t.rna;
  v.b = t.rb0 + c / t.rna;
  v.own = v.a >= t.a0 && v.a < t.a0 + t.na && v.b >= t.b0 && v.b < t.b0 + t.nb;
  v.step = sweep_step_toward_light(d, s, v.a, v.b);
  return v;
}

// The voxel's transmittance in slice `slice`, given its extinction, from the previous slice's
// transmittance and extinction over the region (x fastest). A voxel outside the region's valid
// part reads clamped neighbours and is wrong, but only such voxels read it, and the tile's own
// are all valid.
HVC_HD inline float sweep_tile_value(const SweepTileVoxel& v, const LightSweep& s,
                                     const SweepTile& t, int slice, float sigma_here,
                                     const float* prev_t, const float* prev_sigma) {
  if (slice == s.first_slice) return 1.0f;
  auto at = [&](const float* region, int pa, int pb) {
    int px = pa - t.ra0, py = pb - t.rb0;
    px = px < 0 ? 0 : (px >= t.rna ? t.rna - 1 : px);
    py = py < 0 ? 0 : (py >= t.rnb ? t.rnb - 1 : py);
    return region[px + t.rna * py];
  };
  return light_sweep_from(
      sigma_here, v.step, s.step_length, [&](int pa, int pb) { return at(prev_t, pa, pb); },
      [&](int pa, int pb) { return at(prev_sigma, pa, pb); });
}

}  // namespace hvc

namespace hvc {

// The shape of a GPU launch of tiles (kernels/cuda/light_sweep.cuh): its slices, its largest
// region (voxels) and the shared memory a block takes, which holds the transmittance of two
// slices and the extinction of the launch's slices and of the one before, over the region.
struct SweepLaunchPlan {
  int slices = 1;
  int region_cells = 0;
  std::size_t shared_bytes = 0;
};

inline std::size_t sweep_launch_shared_bytes(int slices, int region_cells) {
  return sizeof(float) * static_cast<std::size_t>(slices + 3) * region_cells;
}

// The GPU's tiles: kSweepTile^2 voxels of a slice, in at most the shared memory a kernel gets
// without an opt-in.
constexpr int kSweepTile = 16;
constexpr std::size_t kSweepSharedLimit = 48 * 1024;

// `slices` slices per launch (>= 1) for tiles of `tile` voxels, fewer where their shared memory
// would pass `shared_limit` bytes. A light along a grid axis leans along neither slice axis, so its
// region does not grow with the slices: a launch takes four times as many.
inline SweepLaunchPlan plan_sweep_launch(const LightSweep& s, int slices, int tile = kSweepTile,
                                         std::size_t shared_limit = kSweepSharedLimit) {
  const float ga = s.du[sweep_axis_a(s)], gb = s.du[sweep_axis_b(s)];
  if (ga == 0.0f && gb == 0.0f) slices *= 4;
  SweepLaunchPlan p;
  for (p.slices = slices > 1 ? slices : 1;; --p.slices) {
    p.region_cells =
        sweep_region_extent(ga, tile, p.slices) * sweep_region_extent(gb, tile, p.slices);
    p.shared_bytes = sweep_launch_shared_bytes(p.slices, p.region_cells);
    if (p.slices == 1 || p.shared_bytes <= shared_limit) return p;
  }
}

// Plans the sweep for light travelling along `direction` (world). Returns false for a zero or
// non-finite direction.
inline bool plan_light_sweep(const GridGeometryT<float>& geom, GridDims d, Vec3f direction,
                             LightSweep& out) {
  const Vec3f u = geom.inverse_axes * direction;  // direction in index space
  int axis = 0;
  for (int a = 1; a < 3; ++a) {
    if (std::fabs(u[a]) > std::fabs(u[axis])) axis = a;
  }
  if (!(std::fabs(u[axis]) > 0.0f) || !std::isfinite(u[axis])) return false;
  out.axis = axis;
  out.step = u[axis] > 0.0f ? 1 : -1;
  out.first_slice = out.step > 0 ? 0 : d[axis] - 1;
  const float inv = 1.0f / std::fabs(u[axis]);
  out.du = Vec3f{-u.x * inv, -u.y * inv, -u.z * inv};
  out.step_length = length(geom.axes * out.du);
  return true;
}

}  // namespace hvc
