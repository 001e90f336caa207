// CUDA kernel of one slice of the light sweep (kernels/lighting/light_sweep.h).
#pragma once

#include "kernels/lighting/light_sweep.h"

namespace hvc::cuda {

__global__ void light_slice_kernel(const float* sigma, float* transmittance, GridDims d,
                                   LightSweep sweep, int slice, int na, int nb) {
  const int a = static_cast<int>(blockIdx.x * blockDim.x + threadIdx.x);
  const int b = static_cast<int>(blockIdx.y * blockDim.y + threadIdx.y);
  if (a < na && b < nb) light_sweep_voxel(sigma, transmittance, d, sweep, slice, a, b);
}

}  // namespace hvc::cuda
