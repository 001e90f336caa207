#include "core/render/gradient_volume.h"

#include "kernels/render/volume_view.h"

namespace hvc {

std::array<std::shared_ptr<const NodeVolume>, 3> precompute_gradient(const NodeVolume& sdf) {
  const GridDims d = sdf.layout.dims;
  // The renderer's own central difference, evaluated at voxel centres (where trilinear
  // sampling returns the voxel values and clamps at the border exactly as it does per sample).
  const VolumeView view{sdf.values().data(), d, sdf.layout.geometry};
  std::array<std::shared_ptr<NodeVolume>, 3> g;
  for (auto& v : g) {
    v = std::make_shared<NodeVolume>();
    v->layout = sdf.layout;
    v->mutable_values().resize(d.count());
  }
  for (int k = 0; k < d.nz; ++k)
    for (int j = 0; j < d.ny; ++j)
      for (int i = 0; i < d.nx; ++i) {
        const Vec3f w = view.gradient_at_index(Vec3f{float(i), float(j), float(k)},
                                               GradientMethod::kCentralDifference);
        const std::size_t idx = voxel_index(d, i, j, k);
        for (int a = 0; a < 3; ++a) g[static_cast<std::size_t>(a)]->mutable_values()[idx] = w[a];
      }
  return {g[0], g[1], g[2]};
}

}  // namespace hvc
