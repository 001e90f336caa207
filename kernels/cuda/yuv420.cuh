// CUDA kernel for kernels/image/yuv420.h: one thread per 2x2 block (chroma sample).
#pragma once

#include "kernels/image/yuv420.h"

namespace hvc::cuda {

__global__ void yuv420_kernel(const unsigned char* rgb8, Yuv420Layout layout,
                              unsigned char* planes) {
  const int cx = static_cast<int>(blockIdx.x * blockDim.x + threadIdx.x);
  const int cy = static_cast<int>(blockIdx.y * blockDim.y + threadIdx.y);
  if (cx < layout.chroma_width && cy < layout.chroma_height) {
    rgb_to_yuv420_block(rgb8, layout, cx, cy, planes);
  }
}

}  // namespace hvc::cuda
