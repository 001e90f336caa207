// Wire messages to the renderer's requests, checked field by field: every error names the field
// ("camera.eye", "image.width", "time") so a client knows what to fix.
#pragma once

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

StatusOr<CameraSpec> camera_from_proto(const hvcast::v1::Camera& camera, const Scene& scene,
                                       const char* field = "camera");
StatusOr<ImageSettings> image_from_proto(const hvcast::v1::ImageOptions& image,
                                         const ServerConfig& config, const char* field = "image");
Status check_time(const Scene& scene, double time, const char* field = "time");
std::optional<hvcast::v1::Effects> effects_from_proto(const hvcast::v1::EffectsOverride& e);
hvcast::v1::Quality quality_to_proto(QualityPreset q);

// A whole frame request.
StatusOr<RenderRequest> render_request_from_proto(const hvcast::v1::FrameRequest& request,
                                                  const Scene& scene, const ServerConfig& config,
                                                  ImageSettings& image);

}  // namespace hvc::server
