// Wire messages to the renderer's requests, checked field by field: every error names the field
// ("camera.eye", "image.width", "time") so a client knows what to fix.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/audio/probe.h"
#include "core/image/image_io.h"
#include "core/render/renderer.h"
#include "hvcast/v1/service.pb.h"
#include "server/config.h"

namespace hvc::server {

struct ImageSettings {
  int width = 640, height = 480;
  QualityPreset quality = QualityPreset::kInteractive;
  bool quality_given = false;  // the client named a preset (sessions then never refine past it)
  JpegOptions jpeg;
};

// What a request is for, which decides what an absent image or an unspecified quality means.
enum class RequestUse {
  kStill,    // RenderFrame, RenderSequence: FINAL
  kSession,  // Interact, CreateSession, session updates: INTERACTIVE, refined when still
};

// The image a request asks for; the one place its defaults are decided. `image` null (the
// message absent): 640x480 at the use's default quality. Present: width and height are each
// required in 1..max_side (0 is refused, as the proto says), enums must be known values.
StatusOr<ImageSettings> image_from_proto(const hvcast::v1::ImageOptions* image, RequestUse use,
                                         const ServerConfig& config, const char* field = "image");
// The same for a message's optional image field.
template <typename Message>
StatusOr<ImageSettings> image_of(const Message& m, RequestUse use, const ServerConfig& config,
                                 const char* field = "image") {
  return image_from_proto(m.has_image() ? &m.image() : nullptr, use, config, field);
}

// A session's image: as above, REFERENCE refused (it is for single frames), and the cost checked
// at the slowest preset the session renders (FINAL when it refines a still view).
StatusOr<ImageSettings> session_image_from_proto(const hvcast::v1::ImageOptions* image,
                                                 const Scene& scene, const ServerConfig& config,
                                                 BackendKind backend, const char* field = "image");

StatusOr<CameraSpec> camera_from_proto(const hvcast::v1::Camera& camera, const Scene& scene,
                                       const char* field = "camera");
Status check_time(const Scene& scene, double time, const char* field = "time");
// The override's effects, or none where it is not set; an enum value this server does not know
// is an error naming the field.
StatusOr<std::optional<hvcast::v1::Effects>> effects_from_proto(
    const hvcast::v1::EffectsOverride& e, const char* field = "effects");
hvcast::v1::Quality quality_to_proto(QualityPreset q);

// An upper bound on the trilinear samples a frame of this size and preset takes on `scene`
// (every pixel marching the grid's diagonal at the preset's step), and the refusal of a frame
// over the server's limit (ServerConfig::max_frame_samples) with RESOURCE_EXHAUSTED naming both.
double frame_sample_bound(const Scene& scene, int width, int height, QualityPreset quality);
Status check_frame_cost(const Scene& scene, int width, int height, QualityPreset quality,
                        const ServerConfig& config, BackendKind backend);

// A whole frame request (batch priority: it yields to live sessions), its cost checked against
// the server's limit for `backend`.
StatusOr<RenderRequest> render_request_from_proto(const hvcast::v1::FrameRequest& request,
                                                  const Scene& scene, const ServerConfig& config,
                                                  BackendKind backend, ImageSettings& image);

// A RenderSequence request as the frames it renders (batch priority, time swept and camera
// orbited over them), with the JPEG settings and the audio probe where one is asked for; every
// field checked, the cost of its frames too.
struct SequencePlan {
  std::vector<RenderRequest> frames;
  JpegOptions jpeg;
  std::optional<ProbeTarget> audio_probe;  // with audio_seconds in (0, 600]
};
StatusOr<SequencePlan> sequence_from_proto(const hvcast::v1::SequenceRequest& request,
                                           const Scene& scene, const ServerConfig& config,
                                           BackendKind backend);

// What one interactive view is: scene time, camera, image, effects, play rate.
struct SessionView {
  double time = 0.0;
  CameraSpec camera;
  ImageSettings image;
  std::optional<hvcast::v1::Effects> effects;
  double play_rate = 0.0;
  bool loop = false;
};

// A session's first view from a CreateSessionRequest or an Attach: its time, its camera (the
// scene framed where none is given) and its image (session_image_from_proto). `prefix` names
// the message in errors ("attach.").
template <typename Message>
StatusOr<SessionView> session_view_from_proto(const Message& m, const Scene& scene,
                                              const ServerConfig& config, BackendKind backend,
                                              const std::string& prefix = "");

// The template's body, over the message's parts.
StatusOr<SessionView> session_view_from_parts(double time, const hvcast::v1::Camera* camera,
                                              const hvcast::v1::ImageOptions* image,
                                              const Scene& scene, const ServerConfig& config,
                                              BackendKind backend, const std::string& prefix);

template <typename Message>
StatusOr<SessionView> session_view_from_proto(const Message& m, const Scene& scene,
                                              const ServerConfig& config, BackendKind backend,
                                              const std::string& prefix) {
  return session_view_from_parts(m.time(), m.has_camera() ? &m.camera() : nullptr,
                                 m.has_image() ? &m.image() : nullptr, scene, config, backend,
                                 prefix);
}

}  // namespace hvc::server
