#include "server/service.h"

#include "server/metrics_text.h"

#include <google/protobuf/util/json_util.h>

#include <algorithm>
#include <cmath>
#include <deque>
#include <thread>

#include "core/chem/elements.h"
#include "core/field/volume_layout.h"
#include "core/render/camera.h"
#include "core/util/log.h"
#include "kernels/optics/colour_map.h"
#include "server/grpc_status.h"
#include "server/interact_stream.h"
#include "server/stream_outbox.h"

namespace hvc::server {

namespace {

grpc::Status grpc_error(grpc::StatusCode code, const std::string& message) {
  return {code, message};
}

hvcast::v1::Vec3 to_proto(Vec3d v) {
  hvcast::v1::Vec3 p;
  p.set_x(v.x);
  p.set_y(v.y);
  p.set_z(v.z);
  return p;
}

// Finishes a unary call with a status from core.
grpc::ServerUnaryReactor* finish(grpc::CallbackServerContext* ctx, const grpc::Status& s) {
  auto* r = ctx->DefaultReactor();
  r->Finish(s);
  return r;
}

}  // namespace

void fill_frame(const EncodedFrame& f, std::uint64_t sequence, std::uint64_t skipped,
                hvcast::v1::Frame* out) {
  out->set_jpeg(f.jpeg.data(), f.jpeg.size());
  fill_frame_fields(f, sequence, skipped, out);
}

void fill_frame_fields(const EncodedFrame& f, std::uint64_t sequence, std::uint64_t skipped,
                       hvcast::v1::Frame* out) {
  out->set_width(f.width);
  out->set_height(f.height);
  out->set_sequence(sequence);
  out->set_scene_time(f.scene_time);
  out->set_quality(quality_to_proto(f.quality));
  auto* t = out->mutable_timings();
  t->set_evaluate_ms(f.evaluate_ms);
  t->set_render_ms(f.render_ms);
  t->set_kernel_ms(f.kernel_ms);
  t->set_encode_ms(f.encode_ms);
  t->set_samples_per_pixel(f.samples_per_pixel);
  out->set_server_render_start_us(f.render_start_us);
  out->set_server_sent_us(steady_now_us());
  out->set_update_sequence(f.update_sequence);
  out->set_update_client_time_us(f.update_client_time_us);
  out->set_frames_skipped(skipped);
}

void fill_audio(const StampedAudio& a, hvcast::v1::AudioPacket* out) {
  out->set_opus(a.packet.opus.data(), a.packet.opus.size());
  out->set_first_sample(a.packet.first_sample);
  out->set_samples(a.packet.samples);
  out->set_pre_skip(a.pre_skip);
  out->set_scene_time(a.packet.scene_time);
  out->set_probe(a.probe);
  out->set_length_bohr(a.packet.length_bohr);
  out->set_pitch_hz(a.packet.pitch_hz);
  out->set_server_sent_us(steady_now_us());
}

HvcastServiceImpl::HvcastServiceImpl(const ServerConfig& config, DevicePool& devices)
    : config_(config),
      devices_(devices),
      pool_(metrics_, config.pool_buffers ? 64 : 0),
      scenes_(devices, config_) {
  const unsigned cores = std::max(2u, std::thread::hardware_concurrency());
  const int encoders = config_.encode_threads > 0 ? config_.encode_threads
                                                  : static_cast<int>(std::max(2u, cores / 2));
  // Per device by default: eight on CUDA (each renders on its own stream), one on the CPU.
  // Near the device's limit, frames in flight decide latency: on an H100 150 sessions at 720p30
  // had p50 50 ms with four workers and 15 ms with eight; twelve and sixteen did no better
  // (docs/gpu-results/2026-12-21-h100-6ce541e).
  const int renderers =
      config_.render_workers > 0
          ? config_.render_workers
          : devices.size() * (devices.kind() == BackendKind::kCuda ? kCudaRenderWorkers : 1);
  pipeline_ = std::make_unique<FramePipeline>(renderers, config_.batch_workers, encoders, metrics_,
                                              pool_, config_.planar_jpeg);
  sessions_ = std::make_unique<SessionManager>(*pipeline_, metrics_, config_, devices_);
  UploadLimits limits;
  limits.max_bytes_per_client = config_.max_upload_bytes_per_client;
  limits.max_bytes_total = config_.max_upload_bytes;
  limits.max_files_per_client = config_.max_upload_files_per_client;
  limits.expiry_s = config_.upload_expiry_s;
  limits.max_bytes_with_scenes = config_.max_scene_bytes_total;
  uploads_ = std::make_unique<UploadStore>(
      limits, [this] { return scenes_.scene_bytes(); },
      [this] { return scenes_.uploads_in_use(); });
  scenes_.charge_also([this] { return uploads_->bytes(); });
  log::get("server")->info("frames encoded by {}", pipeline_->jpeg_encoder(devices_.backend(0)));
  log::get("server")->info("backend {}; {} render worker(s), {} JPEG encoder(s)",
                           devices.describe(), renderers, encoders);
}

HvcastServiceImpl::~HvcastServiceImpl() { begin_shutdown(); }

Status HvcastServiceImpl::start() { return scenes_.load_startup_scenes(); }

void HvcastServiceImpl::begin_shutdown() {
  if (shutting_down_.exchange(true)) return;
  sessions_->stop(grpc::Status(grpc::StatusCode::UNAVAILABLE, "server shutting down"));
  slow_calls_.stop();
  pipeline_->stop();
}

grpc::Status HvcastServiceImpl::authorize(grpc::CallbackServerContext* ctx) const {
  if (shutting_down()) return grpc_error(grpc::StatusCode::UNAVAILABLE, "server shutting down");
  if (config_.api_token.empty()) return grpc::Status::OK;
  const auto& md = ctx->client_metadata();
  const auto it = md.find("authorization");
  if (it == md.end() ||
      std::string(it->second.data(), it->second.size()) != "Bearer " + config_.api_token) {
    metrics_.refuse(grpc::StatusCode::UNAUTHENTICATED);
    return grpc_error(grpc::StatusCode::UNAUTHENTICATED,
                      "this server needs 'authorization: Bearer TOKEN' metadata");
  }
  return grpc::Status::OK;
}

grpc::ServerUnaryReactor* HvcastServiceImpl::ListScenes(grpc::CallbackServerContext* ctx,
                                                        const hvcast::v1::ListScenesRequest*,
                                                        hvcast::v1::ListScenesResponse* response) {
  if (auto s = authorize(ctx); !s.ok()) return finish(ctx, s);
  for (const auto& served : scenes_.all()) {
    auto* s = response->add_scenes();
    s->set_name(served->scene->name);
    s->set_description(served->scene->spec.description());
    s->set_builtin(served->builtin);
  }
  return finish(ctx, grpc::Status::OK);
}

namespace {

void describe_framing(const Scene& scene, hvcast::v1::Camera* out) {
  const CameraSpec c = scene_framing_camera(scene, 0.0, 0.0);
  *out->mutable_eye() = to_proto(c.eye);
  *out->mutable_target() = to_proto(c.target);
  *out->mutable_up() = to_proto(c.up);
  out->set_fov_deg(c.fov_deg);
}

// Sampled from the kernels' own map, so a client's legend is the renderer's colours.
void describe_legend(const Scene& scene, hvcast::v1::ColourLegend* out) {
  if (scene.transfer_function < 0) return;
  const SceneTreeNode& tf_node = scene.nodes[scene.transfer_function];
  const auto& tf = tf_node.spec.transfer_function();
  const int colour = scene.find(tf.colour());
  if (colour >= 0 && scene.nodes[colour].spec.has_field()) {
    const bool esp = scene.nodes[colour].spec.field().quantity() == hvcast::v1::FieldLeaf::ESP;
    out->set_quantity(esp ? "esp" : "density");
    out->set_unit(esp ? "hartree/e" : "e/bohr^3");
  }
  out->set_min(tf.colour_min());
  out->set_max(tf.colour_max());
  constexpr int kStops = 9;
  for (int i = 0; i < kStops; ++i) {
    const double v = tf.colour_min() + (tf.colour_max() - tf.colour_min()) * i / (kStops - 1);
    const Vec3f rgb = diverging_colour(static_cast<float>(v), static_cast<float>(tf.colour_min()),
                                       static_cast<float>(tf.colour_max()));
    auto* stop = out->add_stops();
    stop->set_value(v);
    stop->set_red(rgb.x);
    stop->set_green(rgb.y);
    stop->set_blue(rgb.z);
  }
}

void describe(const ServedScene& served, hvcast::v1::SceneDescription* out) {
  const Scene& scene = *served.scene;
  out->set_name(scene.name);
  out->set_description(scene.spec.description());
  out->set_time_min(0.0);
  out->set_time_max(1.0);
  out->set_frame_count(scene.series->frame_count());
  const auto& atoms = scene.series->frame(0).atoms;
  for (const Atom& a : atoms) {
    auto* info = out->add_atoms();
    info->set_atomic_number(a.z);
    info->set_symbol(std::string(element_symbol(a.z)));
    *info->mutable_position_bohr() = to_proto(a.pos_bohr);
  }
  for (const ProbeTarget& p : scene.probes) {
    auto* info = out->add_probes();
    info->set_id(p.id);
    info->set_description(p.describe());
    auto m = measure_probe(p, atoms, scene.atom_radius_scale);
    if (m.ok()) {
      info->set_length_bohr_at_start(m->length_bohr);
      auto f = pitch_for_length(scene.sound, m->length_bohr);
      if (f.ok()) info->set_pitch_hz_at_start(*f);
    }
  }
  *out->mutable_effects() = scene.spec.effects();
  double dmin = INFINITY, dmax = -INFINITY, emin = INFINITY, emax = -INFINITY;
  for (int i = 0; i < scene.series->frame_count(); ++i) {
    const auto& f = scene.series->frame(i);
    const auto ds = f.density.stats(), es = f.esp.stats();
    dmin = std::min(dmin, ds.min);
    dmax = std::max(dmax, ds.max);
    emin = std::min(emin, es.min);
    emax = std::max(emax, es.max);
  }
  auto* d = out->add_fields();
  d->set_quantity("density");
  d->set_min(dmin);
  d->set_max(dmax);
  auto* e = out->add_fields();
  e->set_quantity("esp");
  e->set_min(emin);
  e->set_max(emax);
  const GridDims g = scene.series->grid().dims;
  out->add_grid_dims(g.nx);
  out->add_grid_dims(g.ny);
  out->add_grid_dims(g.nz);
  *out->mutable_spec() = scene.spec;
  describe_framing(scene, out->mutable_framing());
  describe_legend(scene, out->mutable_legend());
}

}  // namespace

void describe_scene(const ServedScene& served, hvcast::v1::SceneDescription* out) {
  describe(served, out);
}

grpc::ServerUnaryReactor* HvcastServiceImpl::DescribeScene(
    grpc::CallbackServerContext* ctx, const hvcast::v1::DescribeSceneRequest* request,
    hvcast::v1::SceneDescription* response) {
  if (auto s = authorize(ctx); !s.ok()) return finish(ctx, s);
  auto served = scenes_.find(request->scene());
  if (!served.ok()) return finish(ctx, to_grpc(served.status().with_context("scene")));
  describe(**served, response);
  return finish(ctx, grpc::Status::OK);
}

grpc::ServerUnaryReactor* HvcastServiceImpl::LoadScene(grpc::CallbackServerContext* ctx,
                                                       const hvcast::v1::LoadSceneRequest* request,
                                                       hvcast::v1::SceneDescription* response) {
  if (auto s = authorize(ctx); !s.ok()) return finish(ctx, s);
  auto identity = upload_identity(ctx);
  if (!identity.ok()) return finish(ctx, to_grpc(identity.status()));
  // Reading a series takes seconds for large cubes: off the reactor's thread.
  auto* reactor = ctx->DefaultReactor();
  const bool queued =
      slow_calls_.submit([this, reactor, request, response, load = cube_loader(*identity),
                          owner = client_host(ctx->peer())] {
        StatusOr<std::shared_ptr<ServedScene>> loaded =
            invalid_argument("LoadScene: give file, json or scene");
        switch (request->source_case()) {
          case hvcast::v1::LoadSceneRequest::kFile:
            loaded = scenes_.load_file(request->file(), request->replace(), owner);
            break;
          case hvcast::v1::LoadSceneRequest::kJson:
            loaded = scenes_.load_json(request->json(), request->replace(), owner, load);
            break;
          case hvcast::v1::LoadSceneRequest::kScene:
            loaded = scenes_.load_spec(request->scene(), request->replace(), owner, load);
            break;
          default:
            break;
        }
        if (loaded.ok()) describe(**loaded, response);
        reactor->Finish(to_grpc(loaded.status()));
      });
  if (!queued) {
    reactor->Finish(to_grpc(resource_exhausted(
        "LoadScene: the server is busy loading other scenes; try again in a moment")));
  }
  return reactor;
}

grpc::ServerUnaryReactor* HvcastServiceImpl::UnloadScene(
    grpc::CallbackServerContext* ctx, const hvcast::v1::UnloadSceneRequest* request,
    hvcast::v1::UnloadSceneResponse*) {
  if (auto s = authorize(ctx); !s.ok()) return finish(ctx, s);
  return finish(ctx, to_grpc(scenes_.unload(request->scene())));
}

grpc::ServerUnaryReactor* HvcastServiceImpl::RenderFrame(grpc::CallbackServerContext* ctx,
                                                         const hvcast::v1::FrameRequest* request,
                                                         hvcast::v1::Frame* response) {
  if (auto s = authorize(ctx); !s.ok()) return finish(ctx, s);
  auto served = scenes_.find(request->scene());
  if (!served.ok()) {
    metrics_.refuse(to_grpc(served.status()).error_code());
    return finish(ctx, to_grpc(served.status().with_context("scene")));
  }
  ImageSettings image;
  auto req =
      render_request_from_proto(*request, *(*served)->scene, config_, devices_.kind(), image);
  if (!req.ok()) {
    metrics_.refuse(to_grpc(req.status()).error_code());
    return finish(ctx, to_grpc(req.status()));
  }
  auto* reactor = ctx->DefaultReactor();
  FramePipeline::Job job;
  // The device and the scene's renderer there, held until the frame is sent.
  auto placement = std::make_shared<RenderPlacement>(
      *served, devices_.place_request((*served)->devices_holding()));
  job.renderer = placement->renderer();
  job.request = *req;
  job.jpeg = image.jpeg;
  job.done = [this, reactor, response, placement](StatusOr<std::shared_ptr<EncodedFrame>> f) {
    if (!f.ok()) {
      reactor->Finish(to_grpc(f.status()));
      return;
    }
    fill_frame(**f, 1, 0, response);
    ++metrics_.frames_sent;
    reactor->Finish(grpc::Status::OK);
  };
  pipeline_->submit(std::move(job));
  return reactor;
}

grpc::ServerUnaryReactor* HvcastServiceImpl::CreateSession(
    grpc::CallbackServerContext* ctx, const hvcast::v1::CreateSessionRequest* request,
    hvcast::v1::SessionTokens* response) {
  if (auto s = authorize(ctx); !s.ok()) return finish(ctx, s);
  auto served = scenes_.find(request->scene());
  if (!served.ok()) return finish(ctx, to_grpc(served.status().with_context("scene")));
  auto view = session_view_from_proto(*request, *(*served)->scene, config_, devices_.kind());
  if (!view.ok()) return finish(ctx, to_grpc(view.status()));
  const auto& md = ctx->client_metadata();
  const auto for_whom = md.find("hvcast-on-behalf-of");
  auto creator = creator_of(
      ctx->peer(), for_whom == md.end()
                       ? std::string_view()
                       : std::string_view(for_whom->second.data(), for_whom->second.size()));
  if (!creator.ok()) return finish(ctx, to_grpc(creator.status()));
  auto tokens = sessions_->create_shared(*served, *view, *creator);
  if (!tokens.ok()) return finish(ctx, to_grpc(tokens.status()));
  *response = *tokens;
  return finish(ctx, grpc::Status::OK);
}

std::string HvcastServiceImpl::prometheus_metrics() const {
  MetricsGauges g;
  g.sessions = sessions_->session_count();
  g.shared_sessions = sessions_->shared_count();
  g.backend = devices_.describe();
  g.jpeg_encoder = pipeline_->jpeg_encoder(devices_.backend(0));
  for (int d = 0; d < devices_.size(); ++d) {
    if (auto memory = devices_.backend(d).device_memory(); memory.ok()) {
      g.gpu_memory_used_bytes = g.gpu_memory_used_bytes.value_or(0) + memory->used_bytes;
      g.gpu_memory_total_bytes = g.gpu_memory_total_bytes.value_or(0) + memory->total_bytes;
    }
  }
  g.devices = devices_.loads();
  return prometheus_text(metrics_, g);
}

grpc::ServerUnaryReactor* HvcastServiceImpl::GetStats(grpc::CallbackServerContext* ctx,
                                                      const hvcast::v1::StatsRequest*,
                                                      hvcast::v1::ServerStats* response) {
  if (auto s = authorize(ctx); !s.ok()) return finish(ctx, s);
  response->set_backend(devices_.describe());
  response->set_jpeg_encoder(pipeline_->jpeg_encoder(devices_.backend(0)));
  response->set_frames_rendered(metrics_.frames_rendered);
  response->set_frames_sent(metrics_.frames_sent);
  response->set_frames_skipped(metrics_.frames_skipped);
  response->set_audio_packets_sent(metrics_.audio_packets_sent);
  response->set_render_ms_total(double(metrics_.render_us_total) / 1000.0);
  response->set_encode_ms_total(double(metrics_.encode_us_total) / 1000.0);
  response->set_clients(metrics_.clients);
  response->set_sessions(sessions_->session_count());
  response->set_shared_sessions(sessions_->shared_count());
  response->set_requests_refused(metrics_.requests_refused);
  response->set_buffer_pool_hits(metrics_.pool_hits);
  response->set_buffer_pool_misses(metrics_.pool_misses);
  return finish(ctx, grpc::Status::OK);
}

// ---------------------------------------------------------------------------------------------
// RenderSequence: frames in order, the probe's audio interleaved; one job in the pipeline while
// the previous frame is written.

namespace {

class SequenceReactor final : public grpc::ServerWriteReactor<hvcast::v1::SequenceItem> {
 public:
  SequenceReactor(HvcastServiceImpl& service, std::shared_ptr<ServedScene> scene,
                  std::vector<RenderRequest> frames, JpegOptions jpeg,
                  std::unique_ptr<AudioStream> audio, double audio_seconds, double t0, double t1)
      : service_(service),
        scene_(std::move(scene)),
        placement_(scene_, service.devices().place_request(scene_->devices_holding())),
        frames_(std::move(frames)),
        jpeg_(jpeg),
        audio_(std::move(audio)),
        t0_(t0),
        t1_(t1),
        // Every item in order, none dropped: the pipeline holds one frame ahead, so the queue
        // holds at most one frame and its share of audio.
        outbox_([this](hvcast::v1::SequenceItem& item) { write(item); },
                [this](const grpc::Status& s) { Finish(s); }) {
    ++service_.metrics().clients;
    if (audio_) {
      audio_samples_ = static_cast<std::int64_t>(std::llround(audio_seconds * 48000.0));
      audio_packets_ = (audio_samples_ + audio_->pre_skip() + audio_->frame_samples() - 1) /
                       audio_->frame_samples();
    }
    std::lock_guard<std::mutex> lock(mutex_);
    submit_locked();
  }

  void OnWriteDone(bool ok) override {
    std::lock_guard<std::mutex> lock(mutex_);
    outbox_.write_done(ok);
    finish_when_done_locked();
  }
  void OnCancel() override {
    std::lock_guard<std::mutex> lock(mutex_);
    outbox_.finish(grpc::Status(grpc::StatusCode::CANCELLED, "cancelled"));
  }
  // Never blocks: with a frame still in the pipeline, its completion deletes the reactor.
  void OnDone() override {
    --service_.metrics().clients;
    std::unique_lock<std::mutex> lock(mutex_);
    done_ = true;
    if (in_pipeline_) return;
    lock.unlock();
    delete this;
  }

 private:
  void write(hvcast::v1::SequenceItem& item) {
    if (item.has_frame()) ++service_.metrics().frames_sent;
    if (item.has_audio()) ++service_.metrics().audio_packets_sent;
    StartWrite(&item);
  }

  void submit_locked() {
    if (next_ >= frames_.size() || in_pipeline_ || outbox_.finished()) return;
    FramePipeline::Job job;
    job.renderer = placement_.renderer();
    job.request = frames_[next_];
    job.jpeg = jpeg_;
    in_pipeline_ = true;
    job.done = [this](StatusOr<std::shared_ptr<EncodedFrame>> f) { on_frame(std::move(f)); };
    service_.pipeline().submit(std::move(job));
  }

  void on_frame(StatusOr<std::shared_ptr<EncodedFrame>> f) {
    std::unique_lock<std::mutex> lock(mutex_);
    in_pipeline_ = false;
    if (done_) {
      lock.unlock();
      delete this;
      return;
    }
    if (outbox_.finished()) return;
    if (!f.ok()) {
      outbox_.finish(to_grpc(f.status()));
      return;
    }
    hvcast::v1::SequenceItem item;
    fill_frame(**f, next_ + 1, 0, item.mutable_frame());
    ++next_;
    submit_locked();  // render the next frame while this one is written
    outbox_.push_ordered(std::move(item));
    // The audio up to this frame's share of the sequence, in packet order.
    if (audio_) {
      const std::int64_t until = audio_packets_ * static_cast<std::int64_t>(next_) /
                                 static_cast<std::int64_t>(frames_.size());
      while (audio_done_ < until) {
        const double w = std::min(1.0, double(audio_done_ * audio_->frame_samples()) /
                                           double(std::max<std::int64_t>(audio_samples_, 1)));
        auto packet = audio_->next(t0_ + (t1_ - t0_) * w);
        if (!packet.ok()) {
          outbox_.finish(to_grpc(packet.status().with_context("audio_probe")));
          return;
        }
        StampedAudio a{std::move(packet).value(), audio_->sonifier().probe().id,
                       audio_->pre_skip()};
        hvcast::v1::SequenceItem audio_item;
        fill_audio(a, audio_item.mutable_audio());
        outbox_.push_ordered(std::move(audio_item));
        ++audio_done_;
      }
    }
    finish_when_done_locked();
  }

  // OK once every frame was rendered and every item written.
  void finish_when_done_locked() {
    if (next_ >= frames_.size() && !in_pipeline_ && outbox_.drained()) {
      outbox_.finish(grpc::Status::OK);
    }
  }

  HvcastServiceImpl& service_;
  std::shared_ptr<ServedScene> scene_;
  RenderPlacement placement_;  // where its frames render, while it streams
  std::vector<RenderRequest> frames_;
  JpegOptions jpeg_;
  std::unique_ptr<AudioStream> audio_;
  double t0_, t1_;
  std::int64_t audio_samples_ = 0, audio_packets_ = 0, audio_done_ = 0;

  std::mutex mutex_;
  std::size_t next_ = 0;
  bool in_pipeline_ = false, done_ = false;
  StreamOutbox<hvcast::v1::SequenceItem> outbox_;
};

}  // namespace

grpc::ServerWriteReactor<hvcast::v1::SequenceItem>* HvcastServiceImpl::RenderSequence(
    grpc::CallbackServerContext* ctx, const hvcast::v1::SequenceRequest* request) {
  auto refuse = [&](const grpc::Status& s) {
    metrics_.refuse(s.error_code());
    class Refused final : public grpc::ServerWriteReactor<hvcast::v1::SequenceItem> {
     public:
      explicit Refused(const grpc::Status& s) { Finish(s); }
      void OnDone() override { delete this; }
    };
    return new Refused(s);
  };
  if (auto s = authorize(ctx); !s.ok()) return refuse(s);
  auto served = scenes_.find(request->scene());
  if (!served.ok()) return refuse(to_grpc(served.status().with_context("scene")));
  auto plan = sequence_from_proto(*request, *(*served)->scene, config_, devices_.kind());
  if (!plan.ok()) return refuse(to_grpc(plan.status()));
  std::unique_ptr<AudioStream> audio;
  if (plan->audio_probe) {
    auto stream = AudioStream::create((*served)->scene, *plan->audio_probe);
    if (!stream.ok()) return refuse(to_grpc(stream.status()));
    audio = std::move(stream).value();
  }
  return new SequenceReactor(*this, *served, std::move(plan->frames), plan->jpeg, std::move(audio),
                             request->audio_seconds(), request->time_from(), request->time_to());
}

// ---------------------------------------------------------------------------------------------
// Interact: server/interact_stream.cpp.

grpc::ServerBidiReactor<grpc::ByteBuffer, grpc::ByteBuffer>* HvcastServiceImpl::Interact(
    grpc::CallbackServerContext* ctx) {
  return start_interact(*this, ctx);
}

}  // namespace hvc::server
