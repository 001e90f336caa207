// The gRPC service (callback API): scenes, single frames, sequences, interactive and shared
// sessions, counters. Reactors never block: rendering and encoding run in the frame pipeline,
// and each stream keeps one write in flight with the newest frame waiting behind it.
#pragma once

#include <memory>

#include "hvcast/v1/service.grpc.pb.h"
#include "server/config.h"
#include "server/frame_pipeline.h"
#include "server/scene_registry.h"
#include "server/session.h"
#include "server/slow_calls.h"
#include "server/upload_store.h"

namespace hvc::server {

// Every method on the callback API; Interact registered raw (ByteBuffer in and out) so that its
// reactor parses updates itself and can tell malformed bytes from a clean end
// (server/interact_stream.h).
namespace api = hvcast::v1;
using ServiceBase = api::HvcastService::WithCallbackMethod_ListScenes<
    api::HvcastService::WithCallbackMethod_DescribeScene<
        api::HvcastService::WithCallbackMethod_LoadScene<
            api::HvcastService::WithCallbackMethod_UnloadScene<
                api::HvcastService::WithCallbackMethod_RenderFrame<
                    api::HvcastService::WithCallbackMethod_RenderSequence<
                        api::HvcastService::WithCallbackMethod_CreateSession<
                            api::HvcastService::WithRawCallbackMethod_Interact<
                                api::HvcastService::WithCallbackMethod_GetStats<
                                    api::HvcastService::WithCallbackMethod_CheckUploads<
                                        api::HvcastService::WithCallbackMethod_Upload<
                                            api::HvcastService::WithCallbackMethod_MakeScene<
                                                api::HvcastService::Service>>>>>>>>>>>>;

class HvcastServiceImpl final : public ServiceBase {
 public:
  HvcastServiceImpl(const ServerConfig& config, DevicePool& devices);
  ~HvcastServiceImpl() override;

  Status start();  // loads the startup scenes
  // Ends every stream with UNAVAILABLE and stops the workers; the gRPC server shuts down after.
  void begin_shutdown();

  grpc::ServerUnaryReactor* ListScenes(grpc::CallbackServerContext* ctx,
                                       const hvcast::v1::ListScenesRequest* request,
                                       hvcast::v1::ListScenesResponse* response) override;
  grpc::ServerUnaryReactor* DescribeScene(grpc::CallbackServerContext* ctx,
                                          const hvcast::v1::DescribeSceneRequest* request,
                                          hvcast::v1::SceneDescription* response) override;
  grpc::ServerUnaryReactor* LoadScene(grpc::CallbackServerContext* ctx,
                                      const hvcast::v1::LoadSceneRequest* request,
                                      hvcast::v1::SceneDescription* response) override;
  grpc::ServerUnaryReactor* UnloadScene(grpc::CallbackServerContext* ctx,
                                        const hvcast::v1::UnloadSceneRequest* request,
                                        hvcast::v1::UnloadSceneResponse* response) override;
  grpc::ServerUnaryReactor* RenderFrame(grpc::CallbackServerContext* ctx,
                                        const hvcast::v1::FrameRequest* request,
                                        hvcast::v1::Frame* response) override;
  grpc::ServerWriteReactor<hvcast::v1::SequenceItem>* RenderSequence(
      grpc::CallbackServerContext* ctx, const hvcast::v1::SequenceRequest* request) override;
  grpc::ServerUnaryReactor* CreateSession(grpc::CallbackServerContext* ctx,
                                          const hvcast::v1::CreateSessionRequest* request,
                                          hvcast::v1::SessionTokens* response) override;
  grpc::ServerBidiReactor<grpc::ByteBuffer, grpc::ByteBuffer>* Interact(
      grpc::CallbackServerContext* ctx) override;
  grpc::ServerUnaryReactor* GetStats(grpc::CallbackServerContext* ctx,
                                     const hvcast::v1::StatsRequest* request,
                                     hvcast::v1::ServerStats* response) override;
  // Uploads and scenes made from them (server/upload_calls.cpp).
  grpc::ServerUnaryReactor* CheckUploads(grpc::CallbackServerContext* ctx,
                                         const hvcast::v1::CheckUploadsRequest* request,
                                         hvcast::v1::CheckUploadsResponse* response) override;
  grpc::ServerReadReactor<hvcast::v1::UploadChunk>* Upload(
      grpc::CallbackServerContext* ctx, hvcast::v1::UploadResult* response) override;
  grpc::ServerUnaryReactor* MakeScene(grpc::CallbackServerContext* ctx,
                                      const hvcast::v1::MakeSceneRequest* request,
                                      hvcast::v1::MadeScene* response) override;

  // Pieces the reactors share.
  const ServerConfig& config() const { return config_; }
  Metrics& metrics() { return metrics_; }
  SceneRegistry& scenes() { return scenes_; }
  DevicePool& devices() { return devices_; }
  SessionManager& sessions() { return *sessions_; }
  UploadStore& uploads() { return *uploads_; }
  // Whose uploads a call sees: the API token's (every holder of the server's token is one
  // identity) or, without a token, the peer's host; and the browser a gateway names
  // (hvcast-on-behalf-of). Refused where that metadata is malformed.
  StatusOr<std::string> upload_identity(grpc::CallbackServerContext* ctx) const;
  // How a scene's inline series reads its cubes for `identity`: "sha256:HEX" from its uploads,
  // any other name from the scene folder.
  FieldSeries::CubeLoader cube_loader(const std::string& identity);
  // MakeScene's work, on a SlowCalls thread.
  Status make_scene(const hvcast::v1::MakeSceneRequest& request, const std::string& identity,
                    const std::string& owner, hvcast::v1::MadeScene* response);
  FramePipeline& pipeline() { return *pipeline_; }
  grpc::Status authorize(grpc::CallbackServerContext* ctx) const;
  // The counters and gauges in Prometheus' text format (server/metrics_text.h).
  std::string prometheus_metrics() const;
  bool shutting_down() const { return shutting_down_.load(); }

 private:
  ServerConfig config_;
  DevicePool& devices_;
  mutable Metrics metrics_;  // counted from const paths too (a refused token)
  BufferPool pool_;
  SceneRegistry scenes_;
  std::unique_ptr<FramePipeline> pipeline_;
  std::unique_ptr<SessionManager> sessions_;
  std::unique_ptr<UploadStore> uploads_;
  // Last: stopped (its queue run) before the members its jobs use go.
  SlowCalls slow_calls_;
  std::atomic<bool> shutting_down_{false};
};

// Fills a frame message from an encoded frame (the stream's own sequence and skip count);
// fill_frame_fields fills all but the JPEG (server/frame_bytes.h sends that from the frame).
void fill_frame(const EncodedFrame& f, std::uint64_t sequence, std::uint64_t skipped,
                hvcast::v1::Frame* out);
void fill_frame_fields(const EncodedFrame& f, std::uint64_t sequence, std::uint64_t skipped,
                       hvcast::v1::Frame* out);
void fill_audio(const StampedAudio& a, hvcast::v1::AudioPacket* out);
// DescribeScene's reply for a served scene.
void describe_scene(const ServedScene& served, hvcast::v1::SceneDescription* out);

}  // namespace hvc::server
