// CUDA kernel for kernels/field/sample_points.h.
#pragma once

#include "kernels/field/sample_points.h"

namespace hvc::cuda {

__global__ void sample_points_kernel(const float* volume, GridDims dims, const Vec3f* points,
                                     float* out, int count) {
  const int index = static_cast<int>(blockIdx.x * blockDim.x + threadIdx.x);
  if (index < count) sample_point(volume, dims, points, out, index);
}

}  // namespace hvc::cuda
