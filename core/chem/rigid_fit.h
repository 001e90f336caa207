// The rigid motion that best carries one geometry onto another (Kabsch's problem, solved by
// Horn's quaternion method: no SVD, and never a reflection). Frames of a trajectory that each
// program centred and oriented on its own are aligned with it, so that the molecule does not
// jump between frames.
#pragma once

#include <vector>

#include "core/chem/molecule.h"
#include "core/util/status.h"
#include "kernels/math/vec3.h"

namespace hvc {

// x -> rotation * x + translation.
struct RigidMotion {
  Mat3d rotation = mat3_from_columns(Vec3d{1, 0, 0}, Vec3d{0, 1, 0}, Vec3d{0, 0, 1});
  Vec3d translation{};

  Vec3d apply(Vec3d x) const { return rotation * x + translation; }
  double angle_deg() const;  // of the rotation
};

struct RigidFit {
  RigidMotion motion;
  double rmsd_bohr = 0.0;  // mass-weighted, after the motion
};

// The motion minimising the mass-weighted squared distances from motion(moving[i]) to
// reference[i] (equal weights where every atom's element is unknown, Z = 0). The atoms must be
// the same elements in the same order (an error names the first that differs); at least one
// atom with a weight.
StatusOr<RigidFit> fit_rigid_motion(const std::vector<Atom>& moving,
                                    const std::vector<Atom>& reference);

// Applies a motion to a matrix of column vectors (a grid's axes).
Mat3d rotate_columns(const Mat3d& rotation, const Mat3d& columns);

}  // namespace hvc
