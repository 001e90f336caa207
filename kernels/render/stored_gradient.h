// The "precomputed" normal method's stored gradient (GradientMethod::kPrecomputed): component
// `axis` of an SDF's world-space gradient at voxel (i, j, k), by the renderer's own central
// difference (VolumeView), evaluated at voxel centres, where trilinear sampling returns the voxel
// values and clamps at the border exactly as it does per sample. A body for the backends'
// for_each_voxel (Backend::make_gradient), so the three volumes are made where the SDF lies.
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
  int axis;  // 0, 1, 2: x, y, z
  HVC_HD float operator()(int i, int j, int k) const {
    const VolumeView view{sdf, dims, geometry};
    const Vec3f g = view.gradient_at_index(Vec3f{float(i), float(j), float(k)},
                                           GradientMethod::kCentralDifference);
    return axis == 0 ? g.x : (axis == 1 ? g.y : g.z);
  }
};

}  // namespace hvc
