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

// One thread per line; the scratch holds `n` entries per line, interleaved across lines.
__global__ void edt_pass_kernel(int axis, GridDims d, float spacing, const float* d2_in,
                                const int* feat_in, float* d2_out, int* feat_out,
                                EnvelopeScratch scratch) {
  const long long line = static_cast<long long>(blockIdx.x) * blockDim.x + threadIdx.x;
  const long long lines = edt_line_count(axis, d);
  if (line >= lines) return;
  const EdtLine l = edt_line(axis, d, line);
  // Element e of this line's scratch at [line + e * lines].
  const EnvelopeScratch mine{scratch.sample + line, scratch.value + line, scratch.feature + line,
                             scratch.start + line, lines};
  squared_distance_line(d2_in + l.start, feat_in + l.start, d2_out + l.start, feat_out + l.start,
                        l.stride, l.n, spacing, mine);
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

// The correction passes' blocks, and their tiles: the features of a block's voxels and of a
// border of one voxel, and those features' seed points, in shared memory. The 27 neighbours of
// each voxel are read there, and a seed point is gathered from the volume once per tile voxel
// instead of once per neighbour that holds it.
constexpr int kCorrectBlockX = 8, kCorrectBlockY = 8, kCorrectBlockZ = 4;
constexpr int kTileX = kCorrectBlockX + 2, kTileY = kCorrectBlockY + 2, kTileZ = kCorrectBlockZ + 2;
constexpr int kTileCells = kTileX * kTileY * kTileZ;

struct TileNeighbours {
  const int* features;
  const float* seeds;  // x, y, z per tile voxel
  int x, y, z;         // the voxel's place in the tile
  __device__ int at(int di, int dj, int dk) const {
    return (x + di) + kTileX * ((y + dj) + kTileY * (z + dk));
  }
  __device__ int feature(int di, int dj, int dk) const { return features[at(di, dj, dk)]; }
  __device__ Vec3f seed(int di, int dj, int dk) const {
    const float* p = seeds + 3 * at(di, dj, dk);
    return Vec3f{p[0], p[1], p[2]};
  }
};

// Fills the block's tile (-1 outside the grid) and waits for the block; then the thread's view.
__device__ inline TileNeighbours load_tile(const int* feature, const Vec3f* seed_points, GridDims d,
                                           int* tile_features, float* tile_seeds) {
  const int thread =
      static_cast<int>(threadIdx.x + kCorrectBlockX * (threadIdx.y + kCorrectBlockY * threadIdx.z));
  const int i0 = static_cast<int>(blockIdx.x) * kCorrectBlockX - 1;
  const int j0 = static_cast<int>(blockIdx.y) * kCorrectBlockY - 1;
  const int k0 = static_cast<int>(blockIdx.z) * kCorrectBlockZ - 1;
  constexpr int kThreads = kCorrectBlockX * kCorrectBlockY * kCorrectBlockZ;
  for (int e = thread; e < kTileCells; e += kThreads) {
    const int i = i0 + e % kTileX, j = j0 + (e / kTileX) % kTileY, k = k0 + e / (kTileX * kTileY);
    const int f = voxel_in_bounds(d, i, j, k) ? feature[voxel_index(d, i, j, k)] : -1;
    tile_features[e] = f;
    if (f >= 0) {
      const Vec3f p = seed_points[f];
      tile_seeds[3 * e] = p.x;
      tile_seeds[3 * e + 1] = p.y;
      tile_seeds[3 * e + 2] = p.z;
    }
  }
  __syncthreads();
  return TileNeighbours{tile_features, tile_seeds, static_cast<int>(threadIdx.x) + 1,
                        static_cast<int>(threadIdx.y) + 1, static_cast<int>(threadIdx.z) + 1};
}

// A correction pass (blocks of kCorrectBlock*): each voxel's nearest feature.
__global__ void correct_kernel(const int* feat_in, int* feat_out, const Vec3f* seeds, GridDims d,
                               GridGeometryT<float> geom) {
  __shared__ int tile_features[kTileCells];
  __shared__ float tile_seeds[3 * kTileCells];
  const TileNeighbours nb = load_tile(feat_in, seeds, d, tile_features, tile_seeds);
  int i, j, k;
  if (!voxel_of_thread(d, i, j, k)) return;
  float d2;
  feat_out[voxel_index(d, i, j, k)] =
      nearest_feature(nb, geom.world_from_index({float(i), float(j), float(k)}), d2);
}

// The last correction pass and the signed distance in one (blocks of kCorrectBlock*).
__global__ void correct_final_kernel(const int* feature, const Vec3f* seeds, const float* field,
                                     SeedParams p, GridDims d, GridGeometryT<float> geom,
                                     float empty, float* sdf) {
  __shared__ int tile_features[kTileCells];
  __shared__ float tile_seeds[3 * kTileCells];
  const TileNeighbours nb = load_tile(feature, seeds, d, tile_features, tile_seeds);
  int i, j, k;
  if (!voxel_of_thread(d, i, j, k)) return;
  const std::size_t idx = voxel_index(d, i, j, k);
  sdf[idx] =
      corrected_signed_distance(nb, voxel_inside(field, idx, p),
                                geom.world_from_index({float(i), float(j), float(k)}), empty);
}

// Signed distances where no correction pass runs.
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
