// A read-only view of one node volume as the renderer samples it: values, dimensions and the
// map from world space (bohr) to index space. Plain data, so it travels to the device by value.
#pragma once

#include "kernels/field/grid_geometry.h"
#include "kernels/field/grid_index.h"
#include "kernels/field/trilinear.h"
#include "kernels/hd.h"
#include "kernels/math/vec3.h"

namespace hvc {

enum class GradientMethod : int {
  kCentralDifference = 0,  // six extra samples one voxel apart
  kTrilinearAnalytic = 1,  // derivative of the trilinear interpolant in the sample's cell
  kPrecomputed = 2,        // central differences stored per voxel, interpolated (3 samples;
                           // equal to kCentralDifference away from the border)
};

struct VolumeView {
  const float* data = nullptr;
  GridDims dims{};
  GridGeometryT<float> geometry{};

  HVC_HD bool present() const { return data != nullptr; }
  HVC_HD float sample_index(Vec3f u) const { return sample_trilinear(data, dims, u); }
  HVC_HD float sample(Vec3f world) const { return sample_index(geometry.index_from_world(world)); }

  // Gradient in world space (per bohr): the index-space gradient through the transposed inverse
  // axes, d/dp = (A^-1)^T d/du.
  HVC_HD Vec3f gradient(Vec3f world, GradientMethod method) const {
    return gradient_at_index(geometry.index_from_world(world), method);
  }
  HVC_HD Vec3f gradient_at_index(Vec3f u, GradientMethod method) const {
    const Vec3f g = method == GradientMethod::kTrilinearAnalytic ? trilinear_derivative(u)
                                                                 : central_difference(u);
    const Mat3<float>& m = geometry.inverse_axes;
    return {m.m[0][0] * g.x + m.m[1][0] * g.y + m.m[2][0] * g.z,
            m.m[0][1] * g.x + m.m[1][1] * g.y + m.m[2][1] * g.z,
            m.m[0][2] * g.x + m.m[1][2] * g.y + m.m[2][2] * g.z};
  }

  HVC_HD Vec3f central_difference(Vec3f u) const {
    Vec3f g;
    for (int a = 0; a < 3; ++a) {
      Vec3f lo = u, hi = u;
      lo[a] -= 1.0f;
      hi[a] += 1.0f;
      g[a] = 0.5f * (sample_index(hi) - sample_index(lo));
    }
    return g;
  }

  // The exact derivative of the trilinear interpolant inside the cell holding u (clamped to the
  // grid like sample_trilinear).
  HVC_HD Vec3f trilinear_derivative(Vec3f u) const {
    int i0[3], i1[3];
    float w[3];
    for (int a = 0; a < 3; ++a) {
      const float hi = float(dims[a] - 1);
      // Clamped like sample_trilinear: NaN lands on 0, and no libm call is needed.
      const float c = u[a] > 0.0f ? (u[a] < hi ? u[a] : hi) : 0.0f;
      i0[a] = int(c);  // c >= 0: truncation is floor
      i1[a] = i0[a] + 1 < dims[a] ? i0[a] + 1 : i0[a];
      if (i1[a] == i0[a] && i0[a] > 0) --i0[a];  // the last cell's slope at the upper border
      w[a] = c - float(i0[a]);
      if (w[a] > 1.0f) w[a] = 1.0f;
    }
    auto at = [&](int i, int j, int k) { return data[voxel_index(dims, i, j, k)]; };
    float v[2][2][2];
    for (int k = 0; k < 2; ++k)
      for (int j = 0; j < 2; ++j)
        for (int i = 0; i < 2; ++i)
          v[k][j][i] = at(i ? i1[0] : i0[0], j ? i1[1] : i0[1], k ? i1[2] : i0[2]);
    auto mix = [](float a, float b, float t) { return a + (b - a) * t; };
    const float gx = mix(mix(v[0][0][1] - v[0][0][0], v[0][1][1] - v[0][1][0], w[1]),
                         mix(v[1][0][1] - v[1][0][0], v[1][1][1] - v[1][1][0], w[1]), w[2]);
    const float gy = mix(mix(v[0][1][0] - v[0][0][0], v[0][1][1] - v[0][0][1], w[0]),
                         mix(v[1][1][0] - v[1][0][0], v[1][1][1] - v[1][0][1], w[0]), w[2]);
    const float gz = mix(mix(v[1][0][0] - v[0][0][0], v[1][0][1] - v[0][0][1], w[0]),
                         mix(v[1][1][0] - v[0][1][0], v[1][1][1] - v[0][1][1], w[0]), w[1]);
    return {gx, gy, gz};
  }
};

}  // namespace hvc
