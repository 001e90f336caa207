// The voxel a thread of a 3D launch owns (one thread per voxel), and whether it is in the grid.
#pragma once

#include "kernels/field/grid_index.h"

namespace hvc::cuda {

__device__ inline bool voxel_of_thread(GridDims d, int& i, int& j, int& k) {
  i = static_cast<int>(blockIdx.x * blockDim.x + threadIdx.x);
  j = static_cast<int>(blockIdx.y * blockDim.y + threadIdx.y);
  k = static_cast<int>(blockIdx.z * blockDim.z + threadIdx.z);
  return voxel_in_bounds(d, i, j, k);
}

}  // namespace hvc::cuda
