// The world-space gradient of an SDF volume, stored per voxel (three volumes, x, y, z): the
// "precomputed" normal method. Central differences one voxel apart (one-sided at the borders,
// as the clamped sampler gives them), through the grid's transposed inverse axes. Computed once
// per geometry volume and kept while it lives.
#pragma once

#include <array>
#include <memory>

#include "core/backend/backend.h"

namespace hvc {

std::array<std::shared_ptr<const NodeVolume>, 3> precompute_gradient(const NodeVolume& sdf);

}  // namespace hvc
