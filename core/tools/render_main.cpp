// hvcast-render: one image of a scene, offline.
#include <cstdio>
#include <string>

#include "core/field/volume_layout.h"
#include "core/image/image_io.h"
#include "core/render/renderer.h"
#include "core/util/cli_args.h"
#include "core/util/log.h"
#include "core/util/tool_main.h"

namespace {

// "x,y,z" as a vector (the shared parser gives plain numbers).
hvc::StatusOr<hvc::Vec3d> vec3_arg(std::string_view flag, std::string_view text) {
  HVC_ASSIGN_OR_RETURN(const auto xyz, hvc::parse_vec3_arg(flag, text));
  return hvc::Vec3d{xyz[0], xyz[1], xyz[2]};
}

constexpr const char* kUsage =
    "usage: hvcast-render [--scene NAME|FILE] [--time T] [--size WxH] [--backend cpu|cuda|auto]\n"
    "                     [--quality draft|interactive|final|reference]\n"
    "                     [--eye X,Y,Z] [--target X,Y,Z] [--up X,Y,Z] [--fov DEG]\n"
    "                     [--orbit AZIMUTH,ELEVATION] [--ortho HEIGHT_BOHR]\n"
    "                     [--optical ea|ss] [--shading on|off] [--highlight on|off]\n"
    "                     [--overlay on|off] [--jitter on|off] [--preintegrate on|off]\n"
    "                     [--jpeg-quality Q]\n"
    "                     --out FILE.png|FILE.jpg\n"
    "  Renders one image of the scene (default: the built-in hcn-hnc) at scene time T in [0, 1].\n"
    "  Without --eye the camera frames the scene's grid; --orbit turns it about the target.\n"
    "  Lengths are in bohr. PNG output is lossless; JPEG uses libjpeg-turbo.\n";

struct Options {
  std::string scene = "hcn-hnc";
  std::string out;
  hvc::BackendKind backend = hvc::BackendKind::kAuto;
  hvc::RenderRequest request;
  bool eye_given = false, target_given = false;
  hvc::Vec3d eye, target, up{0, 1, 0};
  double fov = 35.0, azimuth = 0.0, elevation = 0.0;
  bool orbit_given = false;
  bool ortho = false;
  double ortho_height = 0.0;
  std::string optical, shading, highlight, overlay, jitter, preintegrate;
  int jpeg_quality = 92;
};

hvc::StatusOr<bool> parse_switch(std::string_view flag, std::string_view v) {
  if (v == "on") return true;
  if (v == "off") return false;
  return hvc::invalid_argument(std::string(flag) + ": expected on or off, got '" + std::string(v) +
                               "'");
}

hvc::Status parse(int argc, char** argv, Options& o) {
  hvc::ArgCursor args(argc, argv);
  while (!args.done()) {
    const std::string flag(args.flag());
    HVC_ASSIGN_OR_RETURN(const std::string_view v, args.value());
    if (flag == "--scene") {
      o.scene = v;
    } else if (flag == "--out") {
      o.out = v;
    } else if (flag == "--time") {
      HVC_ASSIGN_OR_RETURN(o.request.time, hvc::parse_number_arg(flag, v));
    } else if (flag == "--size") {
      HVC_ASSIGN_OR_RETURN(const hvc::ImageSize s, hvc::parse_size_arg(flag, v));
      o.request.width = s.width;
      o.request.height = s.height;
    } else if (flag == "--backend") {
      HVC_ASSIGN_OR_RETURN(o.backend, hvc::parse_backend_kind(v));
    } else if (flag == "--quality") {
      HVC_ASSIGN_OR_RETURN(o.request.quality, hvc::parse_quality(v));
    } else if (flag == "--eye") {
      HVC_ASSIGN_OR_RETURN(o.eye, vec3_arg(flag, v));
      o.eye_given = true;
    } else if (flag == "--target") {
      HVC_ASSIGN_OR_RETURN(o.target, vec3_arg(flag, v));
      o.target_given = true;
    } else if (flag == "--up") {
      HVC_ASSIGN_OR_RETURN(o.up, vec3_arg(flag, v));
    } else if (flag == "--fov") {
      HVC_ASSIGN_OR_RETURN(o.fov, hvc::parse_number_arg(flag, v));
    } else if (flag == "--orbit") {
      const std::size_t comma = v.find(',');
      if (comma == std::string_view::npos) {
        return hvc::invalid_argument("--orbit: expected AZIMUTH,ELEVATION in degrees");
      }
      HVC_ASSIGN_OR_RETURN(o.azimuth, hvc::parse_number_arg(flag, v.substr(0, comma)));
      HVC_ASSIGN_OR_RETURN(o.elevation, hvc::parse_number_arg(flag, v.substr(comma + 1)));
      o.orbit_given = true;
    } else if (flag == "--ortho") {
      HVC_ASSIGN_OR_RETURN(o.ortho_height, hvc::parse_number_arg(flag, v));
      o.ortho = true;
    } else if (flag == "--optical") {
      if (v != "ea" && v != "ss") {
        return hvc::invalid_argument("--optical: expected ea or ss, got '" + std::string(v) + "'");
      }
      o.optical = v;
    } else if (flag == "--shading") {
      HVC_RETURN_IF_ERROR(parse_switch(flag, v).status());
      o.shading = v;
    } else if (flag == "--highlight") {
      HVC_RETURN_IF_ERROR(parse_switch(flag, v).status());
      o.highlight = v;
    } else if (flag == "--jitter") {
      HVC_RETURN_IF_ERROR(parse_switch(flag, v).status());
      o.jitter = v;
    } else if (flag == "--preintegrate") {
      HVC_RETURN_IF_ERROR(parse_switch(flag, v).status());
      o.preintegrate = v;
    } else if (flag == "--overlay") {
      HVC_RETURN_IF_ERROR(parse_switch(flag, v).status());
      o.overlay = v;
    } else if (flag == "--jpeg-quality") {
      HVC_ASSIGN_OR_RETURN(const long long q, hvc::parse_integer_arg(flag, v, 1, 100));
      o.jpeg_quality = static_cast<int>(q);
    } else {
      return hvc::invalid_argument("unknown option '" + flag + "'");
    }
  }
  if (o.out.empty()) return hvc::invalid_argument("--out FILE.png|FILE.jpg is required");
  HVC_RETURN_IF_ERROR(hvc::check_field_of_view(o.fov));
  return hvc::ok_status();
}

int run(const Options& o) {
  auto scene = hvc::load_scene(o.scene);
  if (!scene.ok()) {
    std::fprintf(stderr, "hvcast-render: %s\n", scene.status().to_string().c_str());
    return 1;
  }
  auto backend = hvc::make_backend(o.backend);
  if (!backend.ok()) {
    std::fprintf(stderr, "hvcast-render: %s\n", backend.status().to_string().c_str());
    return 1;
  }
  auto shared = std::make_shared<const hvc::Scene>(std::move(scene).value());
  hvc::RenderRequest req = o.request;
  const hvc::VolumeLayout layout = hvc::volume_layout(shared->series->grid());
  req.camera = hvc::framing_camera(layout, 20.0, 25.0, o.fov);
  if (o.eye_given || o.target_given) {
    if (o.eye_given) req.camera.eye = o.eye;
    if (o.target_given) req.camera.target = o.target;
  }
  req.camera.up = o.up;
  req.camera.fov_deg = o.fov;
  req.camera.orthographic = o.ortho;
  req.camera.ortho_height = o.ortho_height;
  if (o.orbit_given) req.camera = hvc::orbit(req.camera, o.azimuth, o.elevation);
  hvcast::v1::Effects fx = shared->spec.effects();
  if (!o.optical.empty()) {
    fx.set_optical_model(o.optical == "ss" ? hvcast::v1::Effects::SINGLE_SCATTERING
                                           : hvcast::v1::Effects::EMISSION_ABSORPTION);
  }
  if (!o.shading.empty()) fx.set_shading(o.shading == "on");
  if (!o.highlight.empty()) fx.set_isosurface_highlight(o.highlight == "on");
  if (!o.overlay.empty()) fx.set_balls_and_sticks(o.overlay == "on");
  req.effects = fx;
  if (!o.jitter.empty() || !o.preintegrate.empty()) {  // the preset's knobs, with these as asked
    hvc::QualitySettings q = hvc::quality_settings(req.quality);
    if (!o.jitter.empty()) q.jitter = o.jitter == "on";
    if (!o.preintegrate.empty()) q.preintegrate = o.preintegrate == "on";
    req.settings = q;
  }

  hvc::SceneRenderer renderer(shared, **backend);
  auto image = renderer.render(req);
  if (!image.ok()) {
    std::fprintf(stderr, "hvcast-render: %s\n", image.status().to_string().c_str());
    return 1;
  }
  hvc::Rgb8Image rgb{image->pixels.width, image->pixels.height, std::move(image->pixels.rgb8)};
  hvc::JpegOptions jpeg;
  jpeg.quality = o.jpeg_quality;
  const hvc::Status written = hvc::write_image_file(o.out, rgb, jpeg);
  if (!written.ok()) {
    std::fprintf(stderr, "hvcast-render: %s\n", written.to_string().c_str());
    return 1;
  }
  const double pixels = double(rgb.width) * rgb.height;
  std::printf("%s: %dx%d, scene %s t=%.4f, %s quality, step %.4f bohr, backend %s\n", o.out.c_str(),
              rgb.width, rgb.height, shared->name.c_str(), req.time, hvc::quality_name(req.quality),
              image->step_bohr, (*backend)->describe().c_str());
  std::printf("  evaluate %.2f ms, render %.2f ms", image->evaluate_ms, image->render_ms);
  if (image->kernel_ms >= 0) std::printf(" (kernel %.3f ms)", image->kernel_ms);
  std::printf(", %.1f samples per pixel\n", double(image->pixels.samples) / pixels);
  // The camera in the scene's world frame (bohr), for another program to see the same view.
  const hvc::CameraSpec& c = req.camera;
  std::printf(
      "  camera --eye %.6f,%.6f,%.6f --target %.6f,%.6f,%.6f --up %.6f,%.6f,%.6f --fov %g\n",
      c.eye.x, c.eye.y, c.eye.z, c.target.x, c.target.y, c.target.z, c.up.x, c.up.y, c.up.z,
      c.fov_deg);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  hvc::log::init("warn");
  Options o;
  return hvc::tool_main(
      "hvcast-render", kUsage, argc, argv, [&] { return parse(argc, argv, o); },
      [&] { return run(o); });
}
