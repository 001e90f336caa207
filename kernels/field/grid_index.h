// The one voxel-indexing helper. Volumes are stored x fastest, then y, then z:
// index(i, j, k) = i + nx * (j + ny * k). Every loop over a volume goes through here, so that
// non-cubic grids are right everywhere or wrong everywhere (and the tests catch it).
#pragma once

#include <cstddef>
#include <cstdint>

#include "kernels/hd.h"

namespace hvc {

struct GridDims {
  int nx = 0, ny = 0, nz = 0;

  HVC_HD constexpr std::size_t count() const {
    return static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny) *
           static_cast<std::size_t>(nz);
  }
  HVC_HD constexpr int operator[](int axis) const { return axis == 0 ? nx : (axis == 1 ? ny : nz); }
  HVC_HD constexpr bool operator==(const GridDims& o) const {
    return nx == o.nx && ny == o.ny && nz == o.nz;
  }
};

HVC_HD constexpr std::size_t voxel_index(GridDims d, int i, int j, int k) {
  return static_cast<std::size_t>(i) +
         static_cast<std::size_t>(d.nx) *
             (static_cast<std::size_t>(j) +
              static_cast<std::size_t>(d.ny) * static_cast<std::size_t>(k));
}

struct VoxelCoord {
  int i, j, k;
};

HVC_HD constexpr VoxelCoord voxel_coord(GridDims d, std::size_t index) {
  const std::size_t plane = static_cast<std::size_t>(d.nx) * static_cast<std::size_t>(d.ny);
  const std::size_t k = index / plane;
  const std::size_t rest = index - k * plane;
  const std::size_t j = rest / static_cast<std::size_t>(d.nx);
  const std::size_t i = rest - j * static_cast<std::size_t>(d.nx);
  return {static_cast<int>(i), static_cast<int>(j), static_cast<int>(k)};
}

HVC_HD constexpr bool voxel_in_bounds(GridDims d, int i, int j, int k) {
  return i >= 0 && j >= 0 && k >= 0 && i < d.nx && j < d.ny && k < d.nz;
}

}  // namespace hvc
