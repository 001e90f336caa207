// One grid for a whole series. Programs fit each cube's box to its geometry (psi4, NWChem,
// Gaussian's cubegen), so the frames of a trajectory, and even the density and ESP of one frame,
// can come on different grids. The series picks a world grid, the union of every box at the
// finest spacing among them (coarser where that would pass a memory bound), and resamples every
// field onto it; a field whose box misses part of the union is padded with its far value (the
// mean of its outermost voxel layer) and the padding is reported.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "core/field/scalar_field.h"
#include "core/util/status.h"

namespace hvc {

struct WorldGridChoice {
  Grid grid;
  double spacing_bohr = 0.0;
  bool coarsened = false;  // the finest spacing would have passed max_voxels
  double finest_spacing_bohr = 0.0;
};

// The axis-aligned union of the grids' boxes at the finest axis step among them, within
// max_voxels points.
StatusOr<WorldGridChoice> choose_world_grid(const std::vector<const Grid*>& grids,
                                            std::size_t max_voxels);

struct ResampleResult {
  ScalarField field;
  double padded_share = 0.0;  // of the world grid's points, outside the source's box
  double far_value = 0.0;
};

// The field trilinearly sampled at every point of `world`; outside its own box, far_value.
ResampleResult resample_field(const ScalarField& field, const Grid& world);

// The mean of a field's outermost voxel layer: what it tends to far from the molecule.
double far_value_of(const ScalarField& field);

}  // namespace hvc
