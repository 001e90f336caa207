#include "server/request_mapping.h"

#include <cmath>
#include <cstdio>

#include "core/audio/probe_sonifier.h"
#include "core/field/volume_layout.h"

namespace hvc::server {
namespace {

Vec3d vec(const hvcast::v1::Vec3& v) { return {v.x(), v.y(), v.z()}; }

}  // namespace

StatusOr<CameraSpec> camera_from_proto(const hvcast::v1::Camera& c, const Scene& scene,
                                       const char* field) {
  const std::string f(field);
  const double fov = c.fov_deg() == 0.0 ? 35.0 : c.fov_deg();
  if (auto s = check_field_of_view(fov); !s.ok()) return s.with_context(f + ".fov_deg");
  CameraSpec spec;
  if (c.frame_scene()) {
    if (!std::isfinite(c.azimuth_deg()) || !std::isfinite(c.elevation_deg())) {
      return invalid_argument(f + ".azimuth_deg/elevation_deg must be finite");
    }
    spec = scene_framing_camera(scene, c.azimuth_deg(), c.elevation_deg(), fov);
  } else {
    if (!c.has_eye() || !c.has_target()) {
      return invalid_argument(f + ": give eye and target (bohr), or set frame_scene");
    }
    spec.eye = vec(c.eye());
    spec.target = vec(c.target());
    spec.up = c.has_up() ? vec(c.up()) : Vec3d{0, 1, 0};
    spec.fov_deg = fov;
  }
  spec.orthographic = c.orthographic();
  spec.ortho_height = c.ortho_height_bohr();
  // The camera's own checks, reported under the field's name.
  if (auto m = make_camera_model(spec, 1, 1); !m.ok()) return m.status().with_context(f);
  return spec;
}

StatusOr<ImageSettings> image_from_proto(const hvcast::v1::ImageOptions* given, RequestUse use,
                                         const ServerConfig& config, const char* field) {
  const std::string f(field);
  ImageSettings s;
  s.quality = use == RequestUse::kStill ? QualityPreset::kFinal : QualityPreset::kInteractive;
  if (given == nullptr) return s;
  const hvcast::v1::ImageOptions& image = *given;
  s.width = image.width();
  s.height = image.height();
  if (s.width < 1 || s.width > config.max_side) {
    return invalid_argument(f + ".width must be in 1.." + std::to_string(config.max_side) +
                            ", not " + std::to_string(s.width));
  }
  if (s.height < 1 || s.height > config.max_side) {
    return invalid_argument(f + ".height must be in 1.." + std::to_string(config.max_side) +
                            ", not " + std::to_string(s.height));
  }
  if (static_cast<long long>(s.width) * s.height > config.max_pixels) {
    return invalid_argument(f + ": " + std::to_string(s.width) + "x" + std::to_string(s.height) +
                            " is more than the server's " + std::to_string(config.max_pixels) +
                            " pixels");
  }
  switch (image.quality()) {
    case hvcast::v1::QUALITY_UNSPECIFIED:
      break;
    case hvcast::v1::DRAFT:
      s.quality = QualityPreset::kDraft;
      break;
    case hvcast::v1::INTERACTIVE:
      s.quality = QualityPreset::kInteractive;
      break;
    case hvcast::v1::FINAL:
      s.quality = QualityPreset::kFinal;
      break;
    case hvcast::v1::REFERENCE:
      s.quality = QualityPreset::kReference;
      break;
    default:
      return invalid_argument(f + ".quality: unknown value " + std::to_string(image.quality()));
  }
  s.quality_given = image.quality() != hvcast::v1::QUALITY_UNSPECIFIED;
  if (image.jpeg_quality() != 0) {
    if (image.jpeg_quality() < 1 || image.jpeg_quality() > 100) {
      return invalid_argument(f + ".jpeg_quality must be in 1..100");
    }
    s.jpeg.quality = image.jpeg_quality();
  }
  switch (image.chroma()) {
    case hvcast::v1::CHROMA_SUBSAMPLING_UNSPECIFIED:
    case hvcast::v1::CHROMA_420:
      s.jpeg.subsampling = ChromaSubsampling::k420;
      break;
    case hvcast::v1::CHROMA_422:
      s.jpeg.subsampling = ChromaSubsampling::k422;
      break;
    case hvcast::v1::CHROMA_444:
      s.jpeg.subsampling = ChromaSubsampling::k444;
      break;
    default:
      return invalid_argument(f + ".chroma: unknown value " + std::to_string(image.chroma()));
  }
  return s;
}

StatusOr<ImageSettings> session_image_from_proto(const hvcast::v1::ImageOptions* given,
                                                 const Scene& scene, const ServerConfig& config,
                                                 BackendKind backend, const char* field) {
  HVC_ASSIGN_OR_RETURN(ImageSettings image,
                       image_from_proto(given, RequestUse::kSession, config, field));
  if (image.quality == QualityPreset::kReference) {
    return invalid_argument(std::string(field) +
                            ".quality REFERENCE is for single frames, not sessions");
  }
  const QualityPreset slowest = image.quality_given ? image.quality : QualityPreset::kFinal;
  HVC_RETURN_IF_ERROR(check_frame_cost(scene, image.width, image.height, slowest, config, backend));
  return image;
}

Status check_time(const Scene& scene, double time, const char* field) {
  if (!std::isfinite(time) || time < 0.0 || time > 1.0) {
    return invalid_argument(std::string(field) + " must be a scene time in [0, 1], not " +
                            std::to_string(time));
  }
  (void)scene;
  return ok_status();
}

StatusOr<std::optional<hvcast::v1::Effects>> effects_from_proto(
    const hvcast::v1::EffectsOverride& e, const char* field) {
  if (!e.set()) return std::optional<hvcast::v1::Effects>();
  if (!hvcast::v1::Effects::OpticalModel_IsValid(e.effects().optical_model())) {
    return invalid_argument(std::string(field) + ".effects.optical_model: unknown value " +
                            std::to_string(e.effects().optical_model()));
  }
  return std::optional<hvcast::v1::Effects>(e.effects());
}

double frame_sample_bound(const Scene& scene, int width, int height, QualityPreset quality) {
  const GridDims d = scene.series->grid().dims;
  const double diagonal_voxels =
      std::sqrt(double(d.nx) * d.nx + double(d.ny) * d.ny + double(d.nz) * d.nz);
  const double steps = diagonal_voxels / double(quality_settings(quality).step_voxels);
  return double(width) * double(height) * std::ceil(steps);
}

Status check_frame_cost(const Scene& scene, int width, int height, QualityPreset quality,
                        const ServerConfig& config, BackendKind backend) {
  const double limit = config.max_frame_samples > 0    ? config.max_frame_samples
                       : backend == BackendKind::kCuda ? kDefaultMaxFrameSamplesCuda
                                                       : kDefaultMaxFrameSamplesCpu;
  const double bound = frame_sample_bound(scene, width, height, quality);
  if (bound <= limit) return ok_status();
  char text[200];
  std::snprintf(text, sizeof text,
                "a %dx%d %s frame of this scene may take %.2g trilinear samples, over this "
                "server's limit of %.2g (--max-frame-gsamples): ask for fewer pixels or a "
                "faster preset",
                width, height, quality_name(quality), bound, limit);
  return resource_exhausted(text);
}

hvcast::v1::Quality quality_to_proto(QualityPreset q) {
  switch (q) {
    case QualityPreset::kDraft:
      return hvcast::v1::DRAFT;
    case QualityPreset::kInteractive:
      return hvcast::v1::INTERACTIVE;
    case QualityPreset::kFinal:
      return hvcast::v1::FINAL;
    case QualityPreset::kReference:
      return hvcast::v1::REFERENCE;
  }
  return hvcast::v1::QUALITY_UNSPECIFIED;
}

StatusOr<RenderRequest> render_request_from_proto(const hvcast::v1::FrameRequest& request,
                                                  const Scene& scene, const ServerConfig& config,
                                                  BackendKind backend, ImageSettings& image) {
  RenderRequest r;
  HVC_RETURN_IF_ERROR(check_time(scene, request.time()));
  r.time = request.time();
  HVC_ASSIGN_OR_RETURN(r.camera, camera_from_proto(request.camera(), scene));
  HVC_ASSIGN_OR_RETURN(image, image_of(request, RequestUse::kStill, config));
  r.width = image.width;
  r.height = image.height;
  r.quality = image.quality;
  HVC_RETURN_IF_ERROR(check_frame_cost(scene, r.width, r.height, r.quality, config, backend));
  HVC_ASSIGN_OR_RETURN(r.effects, effects_from_proto(request.effects()));
  r.priority = WorkPriority::kBatch;
  return r;
}

StatusOr<SequencePlan> sequence_from_proto(const hvcast::v1::SequenceRequest& request,
                                           const Scene& scene, const ServerConfig& config,
                                           BackendKind backend) {
  HVC_RETURN_IF_ERROR(check_time(scene, request.time_from(), "time_from"));
  HVC_RETURN_IF_ERROR(check_time(scene, request.time_to(), "time_to"));
  if (request.frame_count() < 1 || request.frame_count() > config.max_sequence_frames) {
    return invalid_argument("frame_count must be in 1.." +
                            std::to_string(config.max_sequence_frames));
  }
  if (!(std::fabs(request.orbit_deg()) <= 3600.0)) {
    return invalid_argument("orbit_deg must be in [-3600, 3600] degrees");
  }
  hvcast::v1::Camera camera = request.camera();
  if (!request.has_camera()) camera.set_frame_scene(true);
  HVC_ASSIGN_OR_RETURN(const CameraSpec start, camera_from_proto(camera, scene));
  HVC_ASSIGN_OR_RETURN(const ImageSettings image, image_of(request, RequestUse::kStill, config));
  HVC_RETURN_IF_ERROR(
      check_frame_cost(scene, image.width, image.height, image.quality, config, backend));
  HVC_ASSIGN_OR_RETURN(const auto effects, effects_from_proto(request.effects()));
  SequencePlan plan;
  plan.jpeg = image.jpeg;
  if (!request.audio_probe().empty()) {
    if (!(request.audio_seconds() > 0.0 && request.audio_seconds() <= 600.0)) {
      return invalid_argument("audio_seconds must be in (0, 600] with an audio_probe");
    }
    auto probe = find_or_parse_probe(scene, request.audio_probe());
    if (!probe.ok()) return probe.status().with_context("audio_probe");
    plan.audio_probe = *probe;
  }
  const int n = request.frame_count();
  for (int i = 0; i < n; ++i) {
    const double w = n > 1 ? double(i) / double(n - 1) : 0.0;
    RenderRequest r;
    r.time = request.time_from() + (request.time_to() - request.time_from()) * w;
    r.camera = orbit(start, request.orbit_deg() * w, 0.0);
    r.width = image.width;
    r.height = image.height;
    r.quality = image.quality;
    r.effects = effects;
    r.priority = WorkPriority::kBatch;
    plan.frames.push_back(r);
  }
  return plan;
}

StatusOr<SessionView> session_view_from_parts(double time, const hvcast::v1::Camera* camera,
                                              const hvcast::v1::ImageOptions* image,
                                              const Scene& scene, const ServerConfig& config,
                                              BackendKind backend, const std::string& prefix) {
  SessionView view;
  HVC_RETURN_IF_ERROR(check_time(scene, time, (prefix + "time").c_str()));
  view.time = time;
  hvcast::v1::Camera framed;
  if (camera != nullptr) {
    framed = *camera;
  } else {
    framed.set_frame_scene(true);
  }
  HVC_ASSIGN_OR_RETURN(view.camera, camera_from_proto(framed, scene, (prefix + "camera").c_str()));
  HVC_ASSIGN_OR_RETURN(view.image, session_image_from_proto(image, scene, config, backend,
                                                            (prefix + "image").c_str()));
  return view;
}

}  // namespace hvc::server
