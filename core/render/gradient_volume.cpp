#include "core/render/gradient_volume.h"

#include <algorithm>

namespace hvc {

std::array<std::shared_ptr<const NodeVolume>, 3> precompute_gradient(const NodeVolume& sdf) {
  const GridDims d = sdf.layout.dims;
  const Mat3<float>& m = sdf.layout.geometry.inverse_axes;
  std::array<std::shared_ptr<NodeVolume>, 3> g;
  for (auto& v : g) {
    v = std::make_shared<NodeVolume>();
    v->layout = sdf.layout;
    v->values.resize(d.count());
  }
  auto at = [&](int i, int j, int k) { return sdf.values[voxel_index(d, i, j, k)]; };
  for (int k = 0; k < d.nz; ++k)
    for (int j = 0; j < d.ny; ++j)
      for (int i = 0; i < d.nx; ++i) {
        const float gx =
            0.5f * (at(std::min(i + 1, d.nx - 1), j, k) - at(std::max(i - 1, 0), j, k));
        const float gy =
            0.5f * (at(i, std::min(j + 1, d.ny - 1), k) - at(i, std::max(j - 1, 0), k));
        const float gz =
            0.5f * (at(i, j, std::min(k + 1, d.nz - 1)) - at(i, j, std::max(k - 1, 0)));
        const std::size_t idx = voxel_index(d, i, j, k);
        for (int a = 0; a < 3; ++a) {
          g[static_cast<std::size_t>(a)]->values[idx] =
              m.m[0][a] * gx + m.m[1][a] * gy + m.m[2][a] * gz;
        }
      }
  return {g[0], g[1], g[2]};
}

}  // namespace hvc
