// A pinhole (perspective) or orthographic camera as the ray generator sees it: an orthonormal
// basis, the image size and the projection's extent. Built and validated in core/render/camera.h;
// here only the per-pixel ray.
#pragma once

#include "kernels/hd.h"
#include "kernels/math/vec3.h"

namespace hvc {

struct CameraModel {
  Vec3f eye{};
  Vec3f forward{0, 0, -1}, right{1, 0, 0}, up{0, 1, 0};  // orthonormal, right-handed
  int width = 1, height = 1;
  bool orthographic = false;
  // Perspective: tan(vertical fov / 2). Orthographic: half the view height, bohr.
  float half_extent = 0.4f;
};

struct Ray {
  Vec3f origin;
  Vec3f direction;  // unit length
};

// The ray through image position (x, y) in pixels, (0, 0) the top-left corner of the image and
// (width, height) the bottom-right; pixel centres sit at half-integers.
HVC_HD inline Ray camera_ray(const CameraModel& c, float x, float y) {
  const float aspect = float(c.width) / float(c.height);
  const float sx = (2.0f * x / float(c.width) - 1.0f) * aspect * c.half_extent;
  const float sy = (1.0f - 2.0f * y / float(c.height)) * c.half_extent;
  if (c.orthographic) return {c.eye + c.right * sx + c.up * sy, c.forward};
  const Vec3f d = c.forward + c.right * sx + c.up * sy;
  return {c.eye, d * (1.0f / length(d))};
}

}  // namespace hvc
