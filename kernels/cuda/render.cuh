// CUDA kernel for kernels/render/ray_march.h: one thread per pixel, 2D blocks so neighbouring
// rays (which read neighbouring voxels) share a warp.
#pragma once

#include "kernels/cuda/texture_filter.cuh"
#include "kernels/render/ray_march.h"

namespace hvc::cuda {

// Threads per block of the render kernels (16 x 8: neighbouring rays in a warp).
constexpr int kRenderBlockThreads = 128;

// One pixel's ray and the block's sample count. Volumes: RenderVolumes (software filter over
// global memory) or TextureRenderVolumes (texture_filter.cuh).
template <typename Volumes>
__device__ inline void render_block_pixel(const RenderParams& rp, const Volumes& volumes,
                                          unsigned char* rgb8, float* rgb,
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

// The compiler's own register count (168 a thread on sm_90 at 6ce541e, so 3 blocks of
// 128 threads an SM: 19 % occupancy for a latency-bound march).
template <typename Volumes>
__global__ void render_kernel(RenderParams rp, Volumes volumes, unsigned char* rgb8, float* rgb,
                              unsigned long long* samples) {
  render_block_pixel(rp, volumes, rgb8, rgb, samples);
}

// The same with registers capped so that kMinBlocks blocks fit an SM (4: 128 a thread, 6: 80,
// 8: 64), trading spills for warps that hide the march's latency;
// BackendOptions::cuda_render_min_blocks (6 by default).
template <typename Volumes, int kMinBlocks>
__global__ void __launch_bounds__(kRenderBlockThreads, kMinBlocks)
    render_kernel_bounded(RenderParams rp, Volumes volumes, unsigned char* rgb8, float* rgb,
                          unsigned long long* samples) {
  render_block_pixel(rp, volumes, rgb8, rgb, samples);
}

}  // namespace hvc::cuda
