// CUDA kernel for kernels/field/motion_warp.h: one thread per output voxel. The blend's
// pointers must be device pointers (the backend copies the frames and the atoms first).
#pragma once

#include "kernels/cuda/voxel_thread.cuh"
#include "kernels/field/motion_warp.h"

namespace hvc::cuda {

__global__ void warp_blend_kernel(WarpBlend blend, float* out) {
  int i, j, k;
  if (voxel_of_thread(blend.dims, i, j, k))
    out[voxel_index(blend.dims, i, j, k)] = static_cast<float>(warp_blend_value(blend, i, j, k));
}

}  // namespace hvc::cuda
