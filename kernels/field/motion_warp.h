// Motion-compensated interpolation between two frames of a trajectory: the atoms move from
// their positions in one frame to the other's, and each frame's field is warped so that its
// nuclei follow them before the two are blended. At a point x of the interpolated geometry the
// warp looks a frame up at x + d(x), where d blends the atoms' displacements (frame position
// minus interpolated position) with inverse-square-distance weights to the interpolated atoms
// (Shepard's, softened by a small core so they stay finite): at a nucleus d is that atom's own
// displacement, so the frame's density peak lands on the interpolated atom; in between d
// changes over about half the interatomic distance, gently enough that the warp does not fold
// for the steps of a sampled path; far out it is the atoms' mean displacement, so the
// isosurface moves with the molecule.
#pragma once

#include "kernels/field/grid_geometry.h"
#include "kernels/field/grid_index.h"
#include "kernels/field/tricubic.h"
#include "kernels/field/trilinear.h"
#include "kernels/hd.h"
#include "kernels/math/vec3.h"

namespace hvc {

struct MotionWarpAtoms {
  const Vec3d* interpolated = nullptr;  // where the atoms are at this time
  const Vec3d* frame = nullptr;         // where they are in the frame being warped
  int count = 0;
  double core_squared = 0.05 * 0.05;  // bohr^2: the weights' softening at a nucleus
};

// d(x), bohr.
HVC_HD inline Vec3d motion_displacement(Vec3d x, const MotionWarpAtoms& atoms) {
  Vec3d sum{0, 0, 0};
  double weights = 0;
  for (int i = 0; i < atoms.count; ++i) {
    const Vec3d r = x - atoms.interpolated[i];
    const double w = 1.0 / (dot(r, r) + atoms.core_squared);
    sum = sum + (atoms.frame[i] - atoms.interpolated[i]) * w;
    weights += w;
  }
  return weights > 0 ? sum * (1.0 / weights) : Vec3d{0, 0, 0};
}

// One frame as the warp reads it: its field on its own grid, and its atoms.
struct WarpFrame {
  const double* values = nullptr;
  GridDims dims;
  GridGeometry geometry;
  double far_value = 0.0;         // outside its box
  bool border_continues = false;  // on the output grid itself: the border value continues
  const Vec3d* atoms = nullptr;
};

// The field at a time between two frames: each warped so its nuclei sit on the interpolated
// atoms, then (1 - weight) lo + weight hi, at the points of the output grid.
struct WarpBlend {
  GridDims dims;
  GridGeometry geometry;
  const Vec3d* interpolated = nullptr;
  int atom_count = 0;
  WarpFrame lo, hi;
  double weight = 0.0;
  bool linear = false;  // trilinear lookups instead of clamped tricubic
};

HVC_HD inline double warped_value(const WarpFrame& f, const WarpBlend& b, Vec3d x) {
  MotionWarpAtoms atoms;
  atoms.interpolated = b.interpolated;
  atoms.frame = f.atoms;
  atoms.count = b.atom_count;
  const Vec3d u = f.geometry.index_from_world(x + motion_displacement(x, atoms));
  if (!f.border_continues) {
    const double eps = 1e-6;
    for (int a = 0; a < 3; ++a) {
      if (u[a] < -eps || u[a] > f.dims[a] - 1 + eps) return f.far_value;
    }
  }
  return b.linear ? sample_trilinear(f.values, f.dims, u)
                  : sample_tricubic_clamped(f.values, f.dims, u);
}

// The output's value at voxel (i, j, k): one code path for the host loop and the CUDA kernel.
HVC_HD inline double warp_blend_value(const WarpBlend& b, int i, int j, int k) {
  const Vec3d x = b.geometry.world_from_index({double(i), double(j), double(k)});
  const double lo = warped_value(b.lo, b, x), hi = warped_value(b.hi, b, x);
  return lo + (hi - lo) * b.weight;
}

}  // namespace hvc
