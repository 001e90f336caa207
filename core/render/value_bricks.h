// The value range of a volume over bricks of cells, so that the renderer can bound where a volume
// takes values in a given range (MarchParams' band and overlay boxes) without reading it again.
// A brick of `size` cells per axis keeps the min and max of its (size+1)^3 corner voxels: the
// trilinear interpolant anywhere in its cells lies in that range, so a box built from bricks
// holds every point, not only every voxel, whose value may lie in the range asked for.
#pragma once

#include <vector>

#include "core/backend/render_data.h"
#include "kernels/render/ray_box.h"

namespace hvc {

struct BrickRanges {
  GridDims dims;                // the volume's
  int size = 4;                 // cells per brick side
  GridDims bricks;              // bricks per axis
  std::vector<float> min, max;  // per brick, x fastest; a NaN voxel makes its brick -inf..inf
};

// One pass over the volume (each corner voxel read by up to 8 bricks). Bricks of `size` cells;
// 0 picks the smallest power-of-two size from 4 up that keeps the bricks at most
// kMaxBricksPerQuery, so that a box query per frame stays a few microseconds on large grids.
inline constexpr std::size_t kMaxBricksPerQuery = 32768;
BrickRanges summarise_bricks(const NodeVolume& volume, int size = 0);

// The smallest box of whole bricks, in index space and within [0, n-1], holding every point
// whose interpolated value may lie in [lo, hi] (closed); empty when no brick reaches the range.
IndexBox index_box_where(const BrickRanges& ranges, float lo, float hi);

}  // namespace hvc
