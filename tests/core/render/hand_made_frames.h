// Frames over volumes made by hand (a function of world position per voxel), for tests that
// need a scene simpler than a molecule: a sphere, a slab, a step.
#pragma once

#include <memory>

#include "core/backend/backend.h"
#include "core/field/volume_layout.h"
#include "kernels/field/grid_index.h"

namespace hvc::testing {

// A volume of n^3 voxels at spacing h centred on the origin, filled by fn(world).
template <typename Fn>
std::shared_ptr<NodeVolume> volume(int n, float h, Fn&& fn, Vec3f shear = {0, 0, 0}) {
  auto v = std::make_shared<NodeVolume>();
  v->layout.dims = {n, n, n};
  v->layout.geometry.origin = {-0.5f * h * (n - 1), -0.5f * h * (n - 1), -0.5f * h * (n - 1)};
  v->layout.geometry.axes = mat3_from_columns(Vec3f{h, 0, 0}, Vec3f{shear.x * h, h, 0},
                                              Vec3f{shear.y * h, shear.z * h, h});
  v->layout.geometry.inverse_axes = inverse(v->layout.geometry.axes);
  v->mutable_values().resize(v->layout.dims.count());
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        v->mutable_values()[voxel_index(v->layout.dims, i, j, k)] =
            fn(v->layout.geometry.world_from_index({float(i), float(j), float(k)}));
      }
  return v;
}

// A frame over hand-made volumes: shape SDF, colour field, optional overlay; all effects on.
inline RenderFrame frame_of(std::shared_ptr<NodeVolume> sdf, std::shared_ptr<NodeVolume> colour,
                            int w = 24, int h = 18) {
  RenderFrame f;
  f.geometry = sdf;
  f.colour = colour;
  const float span = grid_diagonal(sdf->layout);
  f.params.camera.eye = {0.2f, 0.3f, 1.2f * span};
  f.params.camera.forward = {0, 0, -1};
  f.params.camera.right = {1, 0, 0};
  f.params.camera.up = {0, 1, 0};
  f.params.camera.width = w;
  f.params.camera.height = h;
  f.params.camera.half_extent = 0.45f;
  f.params.march.step = 0.5f * sdf->layout.geometry.axes.m[0][0];
  f.params.march.skip_margin = 0.5f * sdf->layout.geometry.axes.m[0][0];
  f.params.march.trace_epsilon = 0.01f;
  f.params.tf.band_count = 3;
  f.params.shading.depth_scale = span;
  f.params.to_light = Vec3f{0.3f, 0.5f, 0.8f} * (1.0f / length(Vec3f{0.3f, 0.5f, 0.8f}));
  return f;
}

}  // namespace hvc::testing
