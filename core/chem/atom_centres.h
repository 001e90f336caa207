// Atom centres found in the electron density itself: local maxima of the density (nuclei are
// its maxima) refined to sub-voxel precision, as the paper did with ITK.
#pragma once

#include <vector>

#include "core/field/scalar_field.h"

namespace hvc {

struct DensityMaximum {
  Vec3d pos_bohr{};
  double density = 0.0;  // the grid value at the maximum voxel
};

struct AtomCentreOptions {
  // Maxima below this density (e/bohr^3) are ignored: nuclei sit far above it, while the
  // flat tails of a density carry round-off maxima.
  double min_density = 0.05;
};

// Maxima sorted by density, largest first. Sub-voxel refinement takes one Newton step on
// ln(density) with central differences: exact for a Gaussian peak (which is what a Gaussian
// basis set puts at a nucleus) on orthogonal and skewed grids alike.
std::vector<DensityMaximum> find_density_maxima(const ScalarField& density,
                                                const AtomCentreOptions& options = {});

}  // namespace hvc
