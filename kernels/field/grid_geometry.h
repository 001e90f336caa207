// Maps between world space (bohr) and continuous voxel-index space for a grid whose axis
// step vectors may be non-orthogonal: world = origin + axes * index.
#pragma once

#include "kernels/hd.h"
#include "kernels/math/vec3.h"

namespace hvc {

template <typename T>
struct GridGeometryT {
  Vec3<T> origin{};
  Mat3<T> axes{};          // columns: the step vector of each index axis, bohr
  Mat3<T> inverse_axes{};  // inverse of axes

  HVC_HD constexpr Vec3<T> world_from_index(Vec3<T> ijk) const { return origin + axes * ijk; }
  HVC_HD constexpr Vec3<T> index_from_world(Vec3<T> p) const { return inverse_axes * (p - origin); }
  // The same for a packet of positions (kernels/math/lanes.h).
  template <typename F>
  HVC_HD constexpr Vec3<F> index_from_world(Vec3<F> p) const {
    return transform(inverse_axes, p - broadcast<F>(origin));
  }
};

using GridGeometry = GridGeometryT<double>;

}  // namespace hvc
