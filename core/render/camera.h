// Cameras as users give them (eye, target, up, field of view, projection), validated once and
// turned into the kernels' CameraModel. Degenerate cameras are refused with a message naming
// what is wrong: a NaN or infinite component, the eye at the target, up parallel to the view,
// a field of view outside (0, 180) degrees, a non-positive orthographic height.
#pragma once

#include "core/backend/backend.h"
#include "core/util/status.h"
#include "kernels/math/vec3.h"
#include "kernels/render/camera.h"

namespace hvc {

struct CameraSpec {
  Vec3d eye{0, 0, 20};
  Vec3d target{0, 0, 0};
  Vec3d up{0, 1, 0};
  double fov_deg = 35.0;  // vertical field of view (perspective)
  bool orthographic = false;
  double ortho_height = 0.0;  // bohr, the view's full height (orthographic); 0: fit the target
};

// A vertical field of view in (0, 180) degrees.
Status check_field_of_view(double fov_deg);

StatusOr<CameraModel> make_camera_model(const CameraSpec& spec, int width, int height);

// A camera looking at the centre of the grid's box from azimuth/elevation (degrees, about the
// y axis and above the xz plane), far enough that the box's central part fills the view.
CameraSpec framing_camera(const VolumeLayout& layout, double azimuth_deg = 20.0,
                          double elevation_deg = 25.0, double fov_deg = 35.0);

// A camera looking at `centre` from azimuth/elevation, far enough that the sphere of `radius`
// (bohr) fills the view's height.
CameraSpec framing_camera(Vec3d centre, double radius, double azimuth_deg, double elevation_deg,
                          double fov_deg);

struct Scene;
// A scene's framing camera: its Framing sphere where the scene has one (made scenes frame their
// atoms), else the grid's box as above.
CameraSpec scene_framing_camera(const Scene& scene, double azimuth_deg = 20.0,
                                double elevation_deg = 25.0, double fov_deg = 35.0);

// `spec` turned about its target by azimuth/elevation increments (degrees): an orbit path.
CameraSpec orbit(const CameraSpec& spec, double azimuth_deg, double elevation_deg);

}  // namespace hvc
