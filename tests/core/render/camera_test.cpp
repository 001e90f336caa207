// Cameras: validation of degenerate input and the geometry of the generated rays.
#include "core/render/camera.h"

#include <gtest/gtest.h>

#include <cmath>

namespace hvc {
namespace {

TEST(Camera, CentreRayLooksAtTheTarget) {
  CameraSpec s;
  s.eye = {1, 2, 10};
  s.target = {1, 2, 0};
  auto m = make_camera_model(s, 64, 48);
  ASSERT_TRUE(m.ok());
  const Ray r = camera_ray(*m, 32.0f, 24.0f);
  EXPECT_NEAR(r.direction.z, -1.0f, 1e-6f);
  EXPECT_NEAR(length(r.direction), 1.0f, 1e-6f);
}

TEST(Camera, TopLeftPixelLooksUpAndLeftWithTheStatedFieldOfView) {
  CameraSpec s;
  s.fov_deg = 90;
  auto m = make_camera_model(s, 100, 100);
  ASSERT_TRUE(m.ok());
  const Ray top = camera_ray(*m, 50.0f, 0.0f);  // the top edge, centre column
  EXPECT_NEAR(std::atan2(top.direction.y, -top.direction.z), 3.14159265f / 4, 1e-5f);
  const Ray left = camera_ray(*m, 0.0f, 50.0f);
  EXPECT_LT(left.direction.x, 0.0f);
}

TEST(Camera, OrthographicRaysAreParallelAndSpanTheStatedHeight) {
  CameraSpec s;
  s.orthographic = true;
  s.ortho_height = 8;
  auto m = make_camera_model(s, 40, 20);
  ASSERT_TRUE(m.ok());
  const Ray a = camera_ray(*m, 0.0f, 0.0f), b = camera_ray(*m, 40.0f, 20.0f);
  EXPECT_FLOAT_EQ(a.direction.z, b.direction.z);
  EXPECT_NEAR(a.origin.y - b.origin.y, 8.0f, 1e-5f);
  EXPECT_NEAR(b.origin.x - a.origin.x, 16.0f, 1e-5f);
}

TEST(Camera, RefusesDegenerateInputNamingIt) {
  CameraSpec s;
  s.up = {0, 0, 1};  // parallel to the view (eye on +z looking at the origin)
  EXPECT_NE(make_camera_model(s, 8, 8).status().message().find("parallel"), std::string::npos);
  s = {};
  s.target = s.eye;
  EXPECT_NE(make_camera_model(s, 8, 8).status().message().find("coincide"), std::string::npos);
  s = {};
  s.eye.y = std::nan("");
  EXPECT_NE(make_camera_model(s, 8, 8).status().message().find("eye"), std::string::npos);
  s = {};
  s.up = {0, 0, 0};
  EXPECT_NE(make_camera_model(s, 8, 8).status().message().find("up"), std::string::npos);
  for (double fov : {0.0, -5.0, 180.0, 400.0}) {
    s = {};
    s.fov_deg = fov;
    EXPECT_NE(make_camera_model(s, 8, 8).status().message().find("field of view"),
              std::string::npos);
  }
  s = {};
  EXPECT_NE(make_camera_model(s, 0, 8).status().message().find("image size"), std::string::npos);
  EXPECT_NE(make_camera_model(s, 9000, 8).status().message().find("image size"), std::string::npos);
  s.orthographic = true;
  s.ortho_height = -1;
  EXPECT_NE(make_camera_model(s, 8, 8).status().message().find("orthographic"), std::string::npos);
}

TEST(Camera, OrbitKeepsTheDistanceAndPositiveElevationLiftsTheEye) {
  CameraSpec s;
  const CameraSpec o = orbit(s, 40, 30);
  EXPECT_NEAR(length(o.eye - o.target), length(s.eye - s.target), 1e-9);
  EXPECT_GT(o.eye.y, 0.0);
}

}  // namespace
}  // namespace hvc
