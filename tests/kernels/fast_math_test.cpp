// Compiled with -ffast-math (tests/CMakeLists.txt): the per-sample math, inlined here from
// kernels/, must not produce NaN or infinity even where the compiler may assume there are none
// (it drops NaN checks and reassociates). Guards the CUDA build too, where nvcc's --use_fast_math
// and the device's flush-to-zero are common. Checks read the bits, which no flag can fold away.
#include <gtest/gtest.h>

#include <cstring>
#include <vector>

#include "kernels/render/ray_march.h"

namespace hvc {
namespace {

bool finite_bits(float v) {
  std::uint32_t b;
  std::memcpy(&b, &v, sizeof b);
  return (b & 0x7f800000u) != 0x7f800000u;
}

TEST(FastMath, RenderedPixelsOfHardVolumesAreFinite) {
  const int n = 16;
  const GridDims d{n, n, n};
  std::vector<float> sdf(d.count()), esp(d.count()), flat(d.count(), -0.2f);
  GridGeometryT<float> g;
  g.origin = {-2, -2, -2};
  g.axes = mat3_from_columns(Vec3f{0.25f, 0, 0}, Vec3f{0, 0.25f, 0}, Vec3f{0, 0, 0.25f});
  g.inverse_axes = inverse(g.axes);
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const Vec3f p = g.world_from_index({float(i), float(j), float(k)});
        const float r = length(p);
        sdf[voxel_index(d, i, j, k)] = r - 1.0f;
        esp[voxel_index(d, i, j, k)] = r > 0 ? 1.0f / (r * r * r) : 1e30f;  // singular
      }
  for (const std::vector<float>* shape : {&sdf, &flat}) {
    RenderParams rp;
    rp.camera.eye = {0.0f, 0.0f, 0.0f};  // inside the shell for the flat field
    rp.camera.forward = {0, 0, -1};
    rp.camera.width = 16;
    rp.camera.height = 12;
    rp.march.step = 0.01f;
    rp.tf.band_count = 4;
    rp.effects.shading = true;
    rp.to_light = {0, 0, 1};
    rp = with_render_terms(rp);
    RenderVolumes v;
    v.geometry = {shape->data(), d, g};
    v.colour = {esp.data(), d, g};
    std::vector<unsigned char> rgb8(16 * 12 * 3);
    std::vector<float> rgb(rgb8.size());
    for (int y = 0; y < 12; ++y)
      for (int x = 0; x < 16; ++x) render_pixel_into(rp, v, x, y, rgb8.data(), rgb.data());
    for (float c : rgb) ASSERT_TRUE(finite_bits(c));
  }
}

TEST(FastMath, OpacityAndNormalsOfDegenerateInputsAreFinite) {
  for (float sigma : {0.0f, 1e-30f, 1e30f}) {
    for (float dt : {1e-6f, 1.0f, 1e6f}) EXPECT_TRUE(finite_bits(step_opacity(sigma, dt)));
  }
  const Vec3f n = safe_normal(Vec3f{0, 0, 0}, Vec3f{0, 1, 0});
  EXPECT_TRUE(finite_bits(n.x) && finite_bits(n.y) && finite_bits(n.z));
}

}  // namespace
}  // namespace hvc
