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

// One thread per voxel of d, each storing body(i, j, k): the CUDA side of a backend's
// for_each_voxel over a node's body (kernels/sdf/node_ops.h) or a brick's range (the brick
// grid's "voxels", kernels/render/value_bricks.h).
template <typename Body, typename T>
__global__ void for_each_voxel_kernel(GridDims d, Body body, T* out) {
  int i, j, k;
  if (voxel_of_thread(d, i, j, k)) out[voxel_index(d, i, j, k)] = body(i, j, k);
}

// The same for a body whose value is a vector: its x, y and z into three volumes (one pass, where
// three scalar bodies would compute it three times).
template <typename Body, typename T>
__global__ void for_each_voxel_kernel(GridDims d, Body body, T* x, T* y, T* z) {
  int i, j, k;
  if (!voxel_of_thread(d, i, j, k)) return;
  const auto v = body(i, j, k);
  const std::size_t n = voxel_index(d, i, j, k);
  x[n] = v.x;
  y[n] = v.y;
  z[n] = v.z;
}

}  // namespace hvc::cuda
