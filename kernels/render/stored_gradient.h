// The "precomputed" normal method's stored gradient (GradientMethod::kPrecomputed): an SDF's
// world-space gradient at voxel (i, j, k), by the renderer's own central difference
// (VolumeView), evaluated at voxel centres, where trilinear sampling returns the voxel values and
// clamps at the border exactly as it does per sample. A body for the backends' three-output
// for_each_voxel (Backend::make_gradient): its x, y and z go to three volumes, made in one pass
// where the SDF lies.
#pragma once

#include "kernels/field/grid_geometry.h"
#include "kernels/field/grid_index.h"
#include "kernels/hd.h"
#include "kernels/render/volume_view.h"

namespace hvc {

struct GradientVoxel {
  const float* sdf;
  GridDims dims;
  GridGeometryT<float> geometry;
  HVC_HD Vec3f operator()(int i, int j, int k) const {
    const VolumeView view{sdf, dims, geometry};
    return view.gradient_at_index(Vec3f{float(i), float(j), float(k)},
                                  GradientMethod::kCentralDifference);
  }
};

}  // namespace hvc
