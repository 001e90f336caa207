// CUDA kernels of the signed distance transform; the math is kernels/sdf/*.h.
#pragma once

#include "kernels/cuda/voxel_thread.cuh"
#include "kernels/sdf/distance_transform_1d.h"
#include "kernels/sdf/surface_seeds.h"

namespace hvc::cuda {

__global__ void seed_kernel(const float* field, GridDims d, GridGeometryT<float> geom, SeedParams p,
                            float* d2, int* feature, Vec3f* seeds) {
  int i, j, k;
  if (voxel_of_thread(d, i, j, k)) seed_voxel(field, d, geom, p, i, j, k, d2, feature, seeds);
}

// One thread per line; scratch v and z hold `n` (+1) entries per line.
__global__ void edt_pass_kernel(int axis, GridDims d, float spacing, const float* d2_in,
                                const int* feat_in, float* d2_out, int* feat_out, int* v_scratch,
                                float* z_scratch) {
  const long long line = static_cast<long long>(blockIdx.x) * blockDim.x + threadIdx.x;
  if (line >= edt_line_count(axis, d)) return;
  const EdtLine l = edt_line(axis, d, line);
  // Scratch interleaved across lines: element q of this line at [line + q * lines].
  const long long lines = edt_line_count(axis, d);
  squared_distance_line(d2_in + l.start, feat_in + l.start, d2_out + l.start, feat_out + l.start,
                        l.stride, l.n, spacing, v_scratch + line, z_scratch + line, lines);
}

// The x pass as one block per line (voxels of a line are contiguous in memory): the line's
// seeds gathered into shared memory, then each thread takes samples' nearest seed
// (nearest_seed_on_line). A thread per line would stride by a row at every step. Dynamic shared
// memory: nx floats and nx ints.
__global__ void edt_x_pass_kernel(GridDims d, float spacing, const float* d2_in, const int* feat_in,
                                  float* d2_out, int* feat_out) {
  extern __shared__ float line_seeds[];
  const int n = d.nx;
  float* f = line_seeds;
  int* where = reinterpret_cast<int*>(line_seeds + n);
  __shared__ int count;
  const long long start = static_cast<long long>(blockIdx.x) * n;
  if (threadIdx.x == 0) count = 0;
  __syncthreads();
  for (int q = threadIdx.x; q < n; q += blockDim.x) {
    const float fq = d2_in[start + q];
    if (fq >= 0.0f) {
      const int slot = atomicAdd(&count, 1);
      f[slot] = fq;
      where[slot] = q;
    }
  }
  __syncthreads();
  const int m = count;
  for (int q = threadIdx.x; q < n; q += blockDim.x) {
    float d2;
    const int p = nearest_seed_on_line(f, where, m, q, spacing, d2);
    d2_out[start + q] = d2;
    feat_out[start + q] = p < 0 ? -1 : feat_in[start + p];
  }
}

__global__ void correct_kernel(const int* feat_in, int* feat_out, const Vec3f* seeds, GridDims d,
                               GridGeometryT<float> geom) {
  int i, j, k;
  if (voxel_of_thread(d, i, j, k)) correct_feature(feat_in, feat_out, seeds, d, geom, i, j, k);
}

__global__ void finalize_kernel(const int* feature, const Vec3f* seeds, const float* field,
                                SeedParams p, GridDims d, GridGeometryT<float> geom, float empty,
                                float* sdf) {
  int i, j, k;
  if (voxel_of_thread(d, i, j, k)) {
    sdf[voxel_index(d, i, j, k)] =
        signed_distance_from_feature(feature, seeds, field, p, d, geom, empty, i, j, k);
  }
}

}  // namespace hvc::cuda
