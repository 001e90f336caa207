// CUDA kernel for kernels/render/ray_march.h: one thread per pixel, 2D blocks so neighbouring
// rays (which read neighbouring voxels) share a warp.
#pragma once

#include "kernels/cuda/texture_filter.cuh"
#include "kernels/render/ray_march.h"

namespace hvc::cuda {

// Volumes: RenderVolumes (software filter over global memory) or TextureRenderVolumes
// (texture_filter.cuh).
template <typename Volumes>
__global__ void render_kernel(RenderParams rp, Volumes volumes, unsigned char* rgb8, float* rgb,
                              unsigned long long* samples) {
  const int x = static_cast<int>(blockIdx.x * blockDim.x + threadIdx.x);
  const int y = static_cast<int>(blockIdx.y * blockDim.y + threadIdx.y);
  unsigned long long taken = 0;
  if (x < rp.camera.width && y < rp.camera.height) {
    taken = static_cast<unsigned long long>(render_pixel_into(rp, volumes, x, y, rgb8, rgb));
  }
  // One atomic per warp for the sample count.
  for (int offset = 16; offset > 0; offset /= 2)
    taken += __shfl_down_sync(0xffffffffu, taken, offset);
  if ((threadIdx.x + threadIdx.y * blockDim.x) % 32 == 0) atomicAdd(samples, taken);
}

}  // namespace hvc::cuda
