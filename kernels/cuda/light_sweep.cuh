// CUDA kernels of the light sweep (kernels/lighting/light_sweep.h): one slice per launch (the
// baseline), or tiles of several slices per launch.
#pragma once

#include "kernels/cuda/launch_overlap.cuh"
#include "kernels/lighting/light_sweep.h"

namespace hvc::cuda {

__global__ void light_slice_kernel(const float* sigma, float* transmittance, GridDims d,
                                   LightSweep sweep, int slice, int na, int nb) {
  const int a = static_cast<int>(blockIdx.x * blockDim.x + threadIdx.x);
  const int b = static_cast<int>(blockIdx.y * blockDim.y + threadIdx.y);
  if (a < na && b < nb) light_sweep_voxel(sigma, transmittance, d, sweep, slice, a, b);
}

// A block per tile of tile x tile voxels of a slice, sweeping `slices` slices from sweep step
// `first_step` on. SweepTile: a halo of `slices` voxels on the side the light comes from is made
// again in shared memory, so the block waits only on itself between slices. The extinction of the
// launch's slices and of the one before, over the region, is loaded into shared memory at once
// (every load in flight together), so no slice then waits on global memory; plan_sweep_launch
// sizes the launch, and the host gives a thread per region voxel (at most 1024 for any plan).
// Dynamic shared memory (SweepLaunchPlan::shared_bytes): the transmittance of the previous slice
// and of the one being made, then the extinction, slice after slice. Launched to overlap the
// launch before it (BackendOptions::cuda_sweep_overlap), a block loads the extinction while that
// launch still sweeps and waits for it only before reading its last slice.
__global__ void light_tile_kernel(const float* sigma, float* transmittance, GridDims d,
                                  LightSweep sweep, int first_step, int slices, int tile, int na,
                                  int nb) {
  extern __shared__ float region[];
  const SweepTile t = sweep_tile(sweep, static_cast<int>(blockIdx.x) * tile,
                                 static_cast<int>(blockIdx.y) * tile, tile, tile, slices, na, nb);
  const int cells = t.rna * t.rnb;
  const int thread = static_cast<int>(threadIdx.x);
  const int threads = static_cast<int>(blockDim.x);
  const int last = min(first_step + slices, d[sweep.axis]);  // one past this launch's last step
  const int first_loaded = first_step > 0 ? first_step - 1 : 0;
  float* prev_t = region;
  float* next_t = region + cells;
  float* extinction = region + 2 * cells;  // step first_loaded + s at extinction + s * cells
  auto slice_of = [&](int step) { return sweep.first_slice + step * sweep.step; };
  auto index_of = [&](int slice, int c) { return sweep_region_index(d, sweep, t, slice, c); };
  let_next_launch_start();
  for (int e = thread; e < (last - first_loaded) * cells; e += threads) {
    const int s = e / cells;
    extinction[e] = sigma[index_of(slice_of(first_loaded + s), e - s * cells)];
  }
  wait_for_previous_launch();
  if (first_step > 0) {  // the slice before, made by the last launch
    const int slice = slice_of(first_step - 1);
    for (int c = thread; c < cells; c += threads) prev_t[c] = transmittance[index_of(slice, c)];
  }
  __syncthreads();
  // A thread per region voxel (the host sizes the block so): where it is and what its step
  // toward the light reads stay the same through the launch.
  const int c = thread;
  const bool active = c < cells;
  const SweepTileVoxel v = sweep_tile_voxel(d, sweep, t, active ? c : 0);
  for (int step = first_step; step < last; ++step) {
    const float* sigma_here = extinction + (step - first_loaded) * cells;
    // The sweep's first slice reads no slice before it.
    const float* prev_sigma = step > first_loaded ? sigma_here - cells : sigma_here;
    const int slice = slice_of(step);
    if (active) {
      const float value = sweep_tile_value(v, sweep, t, slice, sigma_here[c], prev_t, prev_sigma);
      next_t[c] = value;
      if (v.own) transmittance[sweep_index(d, sweep, slice, v.a, v.b)] = value;
    }
    __syncthreads();
    float* swap = prev_t;
    prev_t = next_t;
    next_t = swap;
  }
}

}  // namespace hvc::cuda
