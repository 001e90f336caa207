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

// Lines per block of the separable passes; each line is made by kParts threads, one per part
// (kernels/sdf/distance_transform_1d.h), so that the device runs that many times the threads of
// a thread per line (the scan is sequential along a line). Blocks of kEdtPassLines * kParts
// threads; a warp holds one part of 32 neighbouring lines, which sit side by side in memory.
// The scratch holds `n` entries per line, interleaved across lines.
constexpr int kEdtPassLines = 64;

template <int kParts>
__global__ void edt_pass_kernel(int axis, GridDims d, float spacing, const float* d2_in,
                                const int* feat_in, float* d2_out, int* feat_out,
                                EnvelopeScratch scratch) {
  __shared__ int sizes[kEdtPassLines][kParts];
  const int part = static_cast<int>(threadIdx.x) / kEdtPassLines;
  const int local = static_cast<int>(threadIdx.x) % kEdtPassLines;
  const long long line = static_cast<long long>(blockIdx.x) * kEdtPassLines + local;
  const long long lines = edt_line_count(axis, d);
  const bool mine = line < lines;
  const EdtLine l = edt_line(axis, d, mine ? line : 0);
  // Element e of this line's scratch at [line + e * lines].
  const EnvelopeScratch line_scratch{scratch.entries + line, lines};
  if (mine) {
    sizes[local][part] = line_part_envelope(d2_in + l.start, feat_in + l.start, l.stride, l.n, part,
                                            kParts, spacing, line_scratch);
  }
  __syncthreads();  // every part's envelope of the block's lines is made
  if (!mine) return;
  fill_line_part<kParts>(d2_out + l.start, feat_out + l.start, l.stride, l.n, part, spacing,
                         line_scratch, sizes[local]);
}

// The seeds and the x pass in one, a block per x line (voxels of a line are contiguous in
// memory): each thread tests its voxels for seeds (writing their seed points) and gathers the
// line's seeds into shared memory, then takes samples' nearest seed (nearest_seed_on_line). A
// seed's squared distance is 0 and its feature its own index, so neither goes through global
// memory, as a seed kernel then an x pass would write and read them; and a thread per line would
// stride by a row at every step. Dynamic shared memory: nx floats and nx ints.
// Registers for 8 blocks of 256 an SM (32; 56 on its own, 4 blocks): the kernel waits on its
// loads and its block's barriers, so more resident blocks hide more of them.
__global__ void __launch_bounds__(256, 8)
    edt_seed_x_pass_kernel(const float* field, GridDims d, GridGeometryT<float> geom, SeedParams p,
                           float spacing, float* d2_out, int* feat_out, Vec3f* seeds) {
  extern __shared__ float line_seeds[];
  const int n = d.nx;
  float* f = line_seeds;
  int* where = reinterpret_cast<int*>(line_seeds + n);
  __shared__ int count;
  const int j = static_cast<int>(blockIdx.x % static_cast<unsigned>(d.ny));
  const int k = static_cast<int>(blockIdx.x / static_cast<unsigned>(d.ny));
  const long long start = static_cast<long long>(blockIdx.x) * n;  // voxel (0, j, k)
  if (threadIdx.x == 0) count = 0;
  __syncthreads();
  for (int q = threadIdx.x; q < n; q += blockDim.x) {
    bool inside;
    if (surface_seed(field, d, p, q, j, k, inside)) {
      seeds[start + q] = surface_seed_point(field, d, geom, p, q, j, k);
      const int slot = atomicAdd(&count, 1);
      f[slot] = 0.0f;
      where[slot] = q;
    }
  }
  __syncthreads();
  const int m = count;
  for (int q = threadIdx.x; q < n; q += blockDim.x) {
    float d2;
    const int seed = nearest_seed_on_line(f, where, m, q, spacing, d2);
    d2_out[start + q] = d2;
    feat_out[start + q] = seed < 0 ? -1 : static_cast<int>(start + seed);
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
  __device__ Vec3f seed(int di, int dj, int dk, int) const {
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

// Whether this thread's voxel is in the grid and within the correction band, and whether any
// of its block's is: a block with none takes its 6 face neighbours from the volumes (cached) and
// loads no tile (most of a grid lies far from the surface).
struct BandVote {
  bool mine, near, block_near;
  std::size_t idx;
};
__device__ inline BandVote vote_band(GridDims d, const float* seed_d2, float band2, int& i, int& j,
                                     int& k) {
  BandVote v;
  v.mine = voxel_of_thread(d, i, j, k);
  v.idx = v.mine ? voxel_index(d, i, j, k) : 0;
  v.near = v.mine && within_correction_band(seed_d2[v.idx], band2);
  v.block_near = __syncthreads_or(v.near) != 0;
  return v;
}

// A correction pass (blocks of kCorrectBlock*): each voxel's nearest feature; beyond the band
// only where `far` (else a voxel there keeps its feature).
// Registers for 6 blocks an SM (40; 48 on its own, 5 blocks), as many as the last pass holds.
__global__ void __launch_bounds__(kCorrectBlockX* kCorrectBlockY* kCorrectBlockZ, 6)
    correct_kernel(const int* feat_in, int* feat_out, const Vec3f* seeds, const float* seed_d2,
                   float band2, bool far, GridDims d, GridGeometryT<float> geom) {
  __shared__ int tile_features[kTileCells];
  __shared__ float tile_seeds[3 * kTileCells];
  int i, j, k;
  const BandVote v = vote_band(d, seed_d2, band2, i, j, k);
  if (!v.block_near) {
    if (v.mine) correct_feature(feat_in, feat_out, seeds, seed_d2, band2, far, d, geom, i, j, k);
    return;
  }
  const TileNeighbours nb = load_tile(feat_in, seeds, d, tile_features, tile_seeds);
  if (!v.mine) return;
  if (!v.near && !far) {
    feat_out[v.idx] = feat_in[v.idx];
    return;
  }
  float d2;
  feat_out[v.idx] =
      corrected_feature(nb, v.near, geom.world_from_index({float(i), float(j), float(k)}), d2);
}

// The last correction pass and the signed distance in one (blocks of kCorrectBlock*).
__global__ void correct_final_kernel(const int* feature, const Vec3f* seeds, const float* seed_d2,
                                     float band2, const float* field, SeedParams p, GridDims d,
                                     GridGeometryT<float> geom, float empty, float* sdf) {
  __shared__ int tile_features[kTileCells];
  __shared__ float tile_seeds[3 * kTileCells];
  int i, j, k;
  const BandVote v = vote_band(d, seed_d2, band2, i, j, k);
  const Vec3f x = geom.world_from_index({float(i), float(j), float(k)});
  if (!v.block_near) {
    if (v.mine) {
      sdf[v.idx] = corrected_signed_distance(VolumeNeighbours{feature, seeds, d, i, j, k}, false,
                                             voxel_inside(field, v.idx, p), x, empty);
    }
    return;
  }
  const TileNeighbours nb = load_tile(feature, seeds, d, tile_features, tile_seeds);
  if (!v.mine) return;
  sdf[v.idx] = corrected_signed_distance(nb, v.near, voxel_inside(field, v.idx, p), x, empty);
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
