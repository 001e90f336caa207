// CUDA kernels for kernels/sdf/node_ops.h: one thread per voxel.
#pragma once

#include "kernels/cuda/voxel_thread.cuh"
#include "kernels/sdf/node_ops.h"

namespace hvc::cuda {

__global__ void primitives_kernel(GridGeometryT<float> g, GridDims d, const SdfPrimitive* prims,
                                  int count, float empty, float* out) {
  int i, j, k;
  if (voxel_of_thread(d, i, j, k))
    out[voxel_index(d, i, j, k)] = primitives_voxel(g, prims, count, empty, i, j, k);
}

__global__ void combine_kernel(SdfCombine op, float smoothness, const float* a, const float* b,
                               float* out, long long n) {
  const long long i = static_cast<long long>(blockIdx.x) * blockDim.x + threadIdx.x;
  if (i < n) out[i] = combine_sdf(op, a[i], b[i], smoothness);
}

__global__ void extinction_kernel(const float* shape, GridDims shape_dims, GridDims lit,
                                  Vec3f ratio, TransferFunctionParams tf, float* sigma) {
  int i, j, k;
  if (voxel_of_thread(lit, i, j, k))
    sigma[voxel_index(lit, i, j, k)] = extinction_voxel(shape, shape_dims, ratio, tf, i, j, k);
}

}  // namespace hvc::cuda
