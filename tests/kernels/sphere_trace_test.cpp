// Sphere tracing against a voxelised sphere SDF: hits land within epsilon of the surface, rays
// tangent to or grazing the sphere neither tunnel through it (within the stated epsilon) nor
// stall, and a ray starting inside walks out first.
#include "kernels/render/sphere_trace.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "kernels/sdf/sdf_primitives.h"

namespace hvc {
namespace {

struct SphereVolume {
  std::vector<float> values;
  VolumeView view;
  Vec3f centre{0.1f, -0.05f, 0.02f};
  float radius = 1.5f;
};

SphereVolume make_sphere() {
  SphereVolume s;
  const int n = 49;
  const float h = 0.125f;
  s.view.dims = {n, n, n};
  s.view.geometry.origin = {-3, -3, -3};
  s.view.geometry.axes = mat3_from_columns(Vec3f{h, 0, 0}, Vec3f{0, h, 0}, Vec3f{0, 0, h});
  s.view.geometry.inverse_axes = inverse(s.view.geometry.axes);
  s.values.resize(s.view.dims.count());
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const Vec3f p = s.view.geometry.world_from_index({float(i), float(j), float(k)});
        s.values[voxel_index(s.view.dims, i, j, k)] = sdf_sphere(p, s.centre, s.radius);
      }
  s.view.data = s.values.data();
  return s;
}

TEST(SphereTrace, HitsLandWithinEpsilonOfTheSurface) {
  SphereVolume s = make_sphere();
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(-0.9f, 0.9f);
  const float eps = 0.01f;
  for (int n = 0; n < 200; ++n) {
    const Vec3f o{-2.9f, u(rng), u(rng)};
    const Ray ray{o, Vec3f{1, 0, 0}};
    const SurfaceHit hit = sphere_trace(s.view, ray, 0.0f, 5.8f, eps);
    ASSERT_TRUE(hit.hit);
    const float exact = sdf_sphere(o + ray.direction * hit.t, s.centre, s.radius);
    EXPECT_LT(std::fabs(exact), eps + 0.01f);  // + trilinear reconstruction error of a sphere
  }
}

TEST(SphereTrace, TangentAndGrazingRaysNeitherTunnelNorStall) {
  SphereVolume s = make_sphere();
  const float eps = 0.01f;
  for (float offset : {-0.02f, -0.005f, 0.0f, 0.005f, 0.02f, 0.1f}) {
    const float y = s.centre.y + s.radius + offset;  // tangent at offset 0
    const Ray ray{{-2.9f, y, s.centre.z}, {1, 0, 0}};
    const SurfaceHit hit = sphere_trace(s.view, ray, 0.0f, 5.8f, eps);
    if (offset < -0.015f) {
      EXPECT_TRUE(hit.hit) << offset;  // clearly inside: must hit
    }
    if (offset > 0.015f + eps) {
      EXPECT_FALSE(hit.hit) << offset;  // clearly outside: must miss
    }
    EXPECT_LT(hit.samples, 6000) << offset;  // each step advances at least epsilon
  }
}

TEST(SphereTrace, RayStartingInsideWalksOutAndSeesNoFrontFace) {
  SphereVolume s = make_sphere();
  const Ray ray{s.centre, {0, 0, 1}};
  const SurfaceHit hit = sphere_trace(s.view, ray, 0.0f, 2.9f, 0.01f);
  EXPECT_FALSE(hit.hit);  // nothing else lies behind the sphere
}

}  // namespace
}  // namespace hvc
