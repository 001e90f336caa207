// The world-space gradient of an SDF volume, stored per voxel (three volumes, x, y, z): the
// "precomputed" normal method: VolumeView's central difference (kernels/render/volume_view.h)
// at every voxel centre. Computed once per geometry volume and kept while it lives.
#pragma once

#include <array>
#include <memory>

#include "core/backend/backend.h"

namespace hvc {

std::array<std::shared_ptr<const NodeVolume>, 3> precompute_gradient(const NodeVolume& sdf);

}  // namespace hvc
