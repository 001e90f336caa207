// A grid as the kernels see it: dimensions plus float geometry.
#pragma once

#include "core/backend/render_data.h"
#include "core/field/grid.h"

namespace hvc {

inline VolumeLayout volume_layout(const Grid& g) { return volume_layout(g.dims, g.geometry); }

}  // namespace hvc
