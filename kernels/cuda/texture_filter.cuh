// Hardware-filtered reads for the CUDA renderer: a node volume as a 3D CUDA array behind a
// texture object (linear filtering, clamped addressing, unnormalised coordinates). The texture
// unit interpolates in one fetch what the software filter does in eight loads and seven lerps,
// but with its weights in 9-bit fixed point (8 fractional bits): an error of up to 1/512 of the
// step between neighbouring voxels, measured by hvcast-bench render. The interpolant's exact
// derivative still reads the values in memory, in the software cell of the same position.
#pragma once

#include <cuda_fp16.h>

#include "kernels/field/grid_index.h"
#include "kernels/render/ray_march.h"
#include "kernels/render/volume_view.h"

namespace hvc::cuda {

struct TextureFilter {
  struct Cell {
    Vec3f texel;  // texel coordinates: index space + 1/2 (the texture's samples sit at centres)
  };
  HVC_HD static Cell locate(GridDims, Vec3f u) { return {{u.x + 0.5f, u.y + 0.5f, u.z + 0.5f}}; }
  // Clamped addressing repeats the border texel beyond the grid, as the software filter does.
  __device__ static float read(const float*, unsigned long long texture, const Cell& c) {
    return tex3D<float>(static_cast<cudaTextureObject_t>(texture), c.texel.x, c.texel.y, c.texel.z);
  }
  HVC_HD static TrilinearCell software_cell(GridDims d, const Cell& c) {
    return trilinear_cell(d, Vec3f{c.texel.x - 0.5f, c.texel.y - 0.5f, c.texel.z - 0.5f});
  }
  // No corners are read: the value is one fetch, the derivative reads memory when asked.
  struct NoCorners {};
  HVC_HD static NoCorners corners(const float*, const Cell&) { return {}; }
  __device__ static float read_corners(const float* data, unsigned long long texture, const Cell& c,
                                       NoCorners) {
    return read(data, texture, c);
  }
  HVC_HD static Vec3f derivative(const float* data, GridDims d, const Cell& c, NoCorners) {
    return trilinear_derivative(data, software_cell(d, c));
  }
};

// A voxel's value rounded to a 16-bit float, for textures of half texels (the texture unit
// widens them to float as it filters).
struct HalfTexelOf {
  const float* values;
  GridDims dims;
  __device__ __half operator()(int i, int j, int k) const {
    return __float2half_rn(values[voxel_index(dims, i, j, k)]);
  }
};

using TextureVolumeView = VolumeViewT<TextureFilter>;
using TextureRenderVolumes = RenderVolumesT<TextureVolumeView>;

}  // namespace hvc::cuda
