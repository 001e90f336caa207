#include "core/render/camera.h"

#include "core/field/volume_layout.h"
#include "core/scene/scene.h"

#include <cmath>
#include <string>

namespace hvc {
namespace {

bool finite(Vec3d v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }
Vec3d normalised(Vec3d v) { return v * (1.0 / length(v)); }
constexpr double kPi = 3.14159265358979323846;

}  // namespace

Status check_field_of_view(double fov_deg) {
  if (!(fov_deg > 0.0 && fov_deg < 180.0)) {
    return invalid_argument("camera field of view must lie in (0, 180) degrees, not " +
                            std::to_string(fov_deg));
  }
  return ok_status();
}

StatusOr<CameraModel> make_camera_model(const CameraSpec& spec, int width, int height) {
  if (width < 1 || height < 1 || width > kMaxImageSide || height > kMaxImageSide) {
    return invalid_argument("image size " + std::to_string(width) + "x" + std::to_string(height) +
                            " is outside 1.." + std::to_string(kMaxImageSide) + " per side");
  }
  if (!finite(spec.eye)) return invalid_argument("camera eye must be finite");
  if (!finite(spec.target)) return invalid_argument("camera target must be finite");
  if (!finite(spec.up)) return invalid_argument("camera up must be finite");
  const Vec3d view = spec.target - spec.eye;
  const double distance = length(view);
  if (!(distance > 1e-9)) return invalid_argument("camera eye and target coincide");
  if (!(length(spec.up) > 1e-12)) return invalid_argument("camera up must be non-zero");
  const Vec3d forward = normalised(view);
  const Vec3d side = cross(forward, normalised(spec.up));
  if (!(length(side) > 1e-6)) {
    return invalid_argument("camera up is parallel to the view direction");
  }
  const Vec3d right = normalised(side);
  const Vec3d up = cross(right, forward);
  CameraModel m;
  m.eye = vec_cast<float>(spec.eye);
  m.forward = vec_cast<float>(forward);
  m.right = vec_cast<float>(right);
  m.up = vec_cast<float>(up);
  m.width = width;
  m.height = height;
  m.orthographic = spec.orthographic;
  HVC_RETURN_IF_ERROR(check_field_of_view(spec.fov_deg));
  if (spec.orthographic) {
    if (!std::isfinite(spec.ortho_height) || spec.ortho_height < 0.0) {
      return invalid_argument("orthographic height must be a positive length (bohr)");
    }
    const double h = spec.ortho_height > 0.0
                         ? spec.ortho_height
                         : 2.0 * distance * std::tan(spec.fov_deg * kPi / 360.0);
    m.half_extent = static_cast<float>(0.5 * h);
  } else {
    m.half_extent = static_cast<float>(std::tan(spec.fov_deg * kPi / 360.0));
  }
  if (!(m.half_extent > 0.0f) || !std::isfinite(m.half_extent)) {
    return invalid_argument("camera field of view gives no finite image extent");
  }
  return m;
}

CameraSpec framing_camera(const VolumeLayout& layout, double azimuth_deg, double elevation_deg,
                          double fov_deg) {
  const GridDims d = layout.dims;
  const Vec3f c = layout.geometry.world_from_index(
      {0.5f * float(d.nx - 1), 0.5f * float(d.ny - 1), 0.5f * float(d.nz - 1)});
  const double radius = 0.5 * grid_diagonal(layout);
  CameraSpec s;
  s.target = vec_cast<double>(c);
  s.fov_deg = fov_deg;
  // The molecule sits inside the box with a margin: frame 70% of the box's bounding sphere.
  const double distance = 0.7 * radius / std::tan(fov_deg * kPi / 360.0);
  s.eye = s.target + Vec3d{0, 0, distance};
  s.up = {0, 1, 0};
  return orbit(s, azimuth_deg, elevation_deg);
}

CameraSpec framing_camera(Vec3d centre, double radius, double azimuth_deg, double elevation_deg,
                          double fov_deg) {
  CameraSpec s;
  s.target = centre;
  s.fov_deg = fov_deg;
  s.eye = s.target + Vec3d{0, 0, radius / std::tan(fov_deg * kPi / 360.0)};
  s.up = {0, 1, 0};
  return orbit(s, azimuth_deg, elevation_deg);
}

CameraSpec scene_framing_camera(const Scene& scene, double azimuth_deg, double elevation_deg,
                                double fov_deg) {
  const auto& f = scene.spec.framing();
  if (f.centre_bohr_size() == 3 && f.radius_bohr() > 0) {
    return framing_camera(Vec3d{f.centre_bohr(0), f.centre_bohr(1), f.centre_bohr(2)},
                          f.radius_bohr(), azimuth_deg, elevation_deg, fov_deg);
  }
  return framing_camera(volume_layout(scene.series->grid()), azimuth_deg, elevation_deg, fov_deg);
}

CameraSpec orbit(const CameraSpec& spec, double azimuth_deg, double elevation_deg) {
  // Rotate the eye about the target: azimuth about `up`, elevation about the camera's right.
  const Vec3d up = normalised(spec.up);
  Vec3d v = spec.eye - spec.target;
  auto rotate = [](Vec3d p, Vec3d axis, double angle) {  // Rodrigues
    const double c = std::cos(angle), s = std::sin(angle);
    return p * c + cross(axis, p) * s + axis * (dot(axis, p) * (1.0 - c));
  };
  v = rotate(v, up, azimuth_deg * kPi / 180.0);
  const Vec3d right = cross(normalised(v * -1.0), up);
  // Positive elevation lifts the eye toward `up` (a positive turn about right would lower it).
  if (length(right) > 1e-9) v = rotate(v, normalised(right), -elevation_deg * kPi / 180.0);
  CameraSpec out = spec;
  out.eye = spec.target + v;
  return out;
}

}  // namespace hvc
