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

}  // namespace hvc
