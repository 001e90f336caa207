#include "server/service.h"

#include <google/protobuf/util/json_util.h>

#include <algorithm>
#include <cmath>
#include <deque>
#include <thread>

#include "core/chem/elements.h"
#include "core/util/log.h"
#include "server/grpc_status.h"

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

// A token bucket: at most `rate` updates per second, bursts of `rate`.
class RateLimit {
 public:
  explicit RateLimit(double rate) : rate_(rate), tokens_(rate) {}
  bool allow() {
    const auto now = std::chrono::steady_clock::now();
    tokens_ = std::min(rate_, tokens_ + rate_ * std::chrono::duration<double>(now - last_).count());
    last_ = now;
    if (tokens_ < 1.0) return false;
    tokens_ -= 1.0;
    return true;
  }

 private:
  double rate_, tokens_;
  std::chrono::steady_clock::time_point last_ = std::chrono::steady_clock::now();
};

}  // namespace

void fill_frame(const EncodedFrame& f, std::uint64_t sequence, std::uint64_t skipped,
                hvcast::v1::Frame* out) {
  out->set_jpeg(f.jpeg.data(), f.jpeg.size());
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

HvcastServiceImpl::HvcastServiceImpl(const ServerConfig& config, Backend& backend)
    : config_(config),
      backend_(backend),
      pool_(metrics_, config.pool_buffers ? 64 : 0),
      scenes_(backend, config_) {
  const unsigned cores = std::max(2u, std::thread::hardware_concurrency());
  const int encoders = config_.encode_threads > 0 ? config_.encode_threads
                                                  : static_cast<int>(std::max(2u, cores / 2));
  const int renderers = config_.render_workers > 0 ? config_.render_workers
                                                   : (backend.kind() == BackendKind::kCuda ? 4 : 1);
  pipeline_ = std::make_unique<FramePipeline>(renderers, config_.batch_workers, encoders, metrics_,
                                              pool_, config_.planar_jpeg);
  sessions_ = std::make_unique<SessionManager>(*pipeline_, metrics_, config_);
  log::get("server")->info("frames encoded by {}", pipeline_->jpeg_encoder(backend_));
  log::get("server")->info("backend {}; {} render worker(s), {} JPEG encoder(s)",
                           backend.describe(), renderers, encoders);
}

HvcastServiceImpl::~HvcastServiceImpl() { begin_shutdown(); }

Status HvcastServiceImpl::start() { return scenes_.load_startup_scenes(); }

void HvcastServiceImpl::begin_shutdown() {
  if (shutting_down_.exchange(true)) return;
  sessions_->stop(grpc::Status(grpc::StatusCode::UNAVAILABLE, "server shutting down"));
  pipeline_->stop();
}

grpc::Status HvcastServiceImpl::authorize(grpc::CallbackServerContext* ctx) const {
  if (shutting_down()) return grpc_error(grpc::StatusCode::UNAVAILABLE, "server shutting down");
  if (config_.api_token.empty()) return grpc::Status::OK;
  const auto& md = ctx->client_metadata();
  const auto it = md.find("authorization");
  if (it == md.end() ||
      std::string(it->second.data(), it->second.size()) != "Bearer " + config_.api_token) {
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
}

}  // namespace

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
  StatusOr<std::shared_ptr<ServedScene>> loaded =
      invalid_argument("LoadScene: give file, json or scene");
  switch (request->source_case()) {
    case hvcast::v1::LoadSceneRequest::kFile:
      loaded = scenes_.load_file(request->file(), request->replace());
      break;
    case hvcast::v1::LoadSceneRequest::kJson:
      loaded = scenes_.load_json(request->json(), request->replace());
      break;
    case hvcast::v1::LoadSceneRequest::kScene:
      loaded = scenes_.load_spec(request->scene(), request->replace());
      break;
    default:
      break;
  }
  if (!loaded.ok()) return finish(ctx, to_grpc(loaded.status()));
  describe(**loaded, response);
  return finish(ctx, grpc::Status::OK);
}

grpc::ServerUnaryReactor* HvcastServiceImpl::RenderFrame(grpc::CallbackServerContext* ctx,
                                                         const hvcast::v1::FrameRequest* request,
                                                         hvcast::v1::Frame* response) {
  if (auto s = authorize(ctx); !s.ok()) return finish(ctx, s);
  auto served = scenes_.find(request->scene());
  if (!served.ok()) {
    ++metrics_.requests_refused;
    return finish(ctx, to_grpc(served.status().with_context("scene")));
  }
  ImageSettings image;
  auto req = render_request_from_proto(*request, *(*served)->scene, config_, image);
  Status cost = req.ok() ? check_frame_cost(*(*served)->scene, req->width, req->height,
                                            req->quality, config_, backend_.kind())
                         : req.status();
  if (!cost.ok()) {
    ++metrics_.requests_refused;
    return finish(ctx, to_grpc(cost));
  }
  auto* reactor = ctx->DefaultReactor();
  FramePipeline::Job job;
  job.scene = *served;
  job.request = *req;
  job.jpeg = image.jpeg;
  job.done = [this, reactor, response](StatusOr<std::shared_ptr<EncodedFrame>> f) {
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
  SessionView view;
  if (auto s = check_time(*(*served)->scene, request->time()); !s.ok())
    return finish(ctx, to_grpc(s));
  view.time = request->time();
  hvcast::v1::Camera camera = request->camera();
  if (!request->has_camera()) camera.set_frame_scene(true);
  auto cam = camera_from_proto(camera, *(*served)->scene);
  if (!cam.ok()) return finish(ctx, to_grpc(cam.status()));
  view.camera = *cam;
  auto image = session_image_from_proto(request->has_image() ? &request->image() : nullptr,
                                        *(*served)->scene, config_, backend_.kind());
  if (!image.ok()) return finish(ctx, to_grpc(image.status()));
  view.image = *image;
  auto tokens = sessions_->create_shared(*served, view);
  if (!tokens.ok()) return finish(ctx, to_grpc(tokens.status()));
  *response = *tokens;
  return finish(ctx, grpc::Status::OK);
}

grpc::ServerUnaryReactor* HvcastServiceImpl::GetStats(grpc::CallbackServerContext* ctx,
                                                      const hvcast::v1::StatsRequest*,
                                                      hvcast::v1::ServerStats* response) {
  if (auto s = authorize(ctx); !s.ok()) return finish(ctx, s);
  response->set_backend(backend_.describe());
  response->set_jpeg_encoder(pipeline_->jpeg_encoder(backend_));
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
        frames_(std::move(frames)),
        jpeg_(jpeg),
        audio_(std::move(audio)),
        t0_(t0),
        t1_(t1) {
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
    writing_ = false;
    if (deferred_finish_) {
      deferred_finish_ = false;
      Finish(finish_status_);
      return;
    }
    if (!ok) {
      finish_locked(grpc::Status(grpc::StatusCode::CANCELLED, "the client went away"));
      return;
    }
    write_next_locked();
  }
  void OnCancel() override {
    std::lock_guard<std::mutex> lock(mutex_);
    finish_locked(grpc::Status(grpc::StatusCode::CANCELLED, "cancelled"));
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
  void submit_locked() {
    if (next_ >= frames_.size() || in_pipeline_ || finished_) return;
    FramePipeline::Job job;
    job.scene = scene_;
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
    if (finished_) return;
    if (!f.ok()) {
      finish_locked(to_grpc(f.status()));
      return;
    }
    hvcast::v1::SequenceItem item;
    fill_frame(**f, next_ + 1, 0, item.mutable_frame());
    queue_.push_back(std::move(item));
    ++next_;
    // The audio up to this frame's share of the sequence, in packet order.
    if (audio_) {
      const std::int64_t until = audio_packets_ * static_cast<std::int64_t>(next_) /
                                 static_cast<std::int64_t>(frames_.size());
      while (audio_done_ < until) {
        const double w = std::min(1.0, double(audio_done_ * audio_->frame_samples()) /
                                           double(std::max<std::int64_t>(audio_samples_, 1)));
        auto packet = audio_->next(t0_ + (t1_ - t0_) * w);
        if (!packet.ok()) {
          finish_locked(to_grpc(packet.status().with_context("audio_probe")));
          return;
        }
        StampedAudio a{std::move(packet).value(), audio_->sonifier().probe().id,
                       audio_->pre_skip()};
        hvcast::v1::SequenceItem audio_item;
        fill_audio(a, audio_item.mutable_audio());
        queue_.push_back(std::move(audio_item));
        ++audio_done_;
      }
    }
    submit_locked();  // render the next frame while this one is written
    write_next_locked();
  }

  void write_next_locked() {
    if (writing_ || finished_) return;
    if (queue_.empty()) {
      if (next_ >= frames_.size() && !in_pipeline_) finish_locked(grpc::Status::OK);
      return;
    }
    current_ = std::move(queue_.front());
    queue_.pop_front();
    if (current_.has_frame()) ++service_.metrics().frames_sent;
    if (current_.has_audio()) ++service_.metrics().audio_packets_sent;
    writing_ = true;
    StartWrite(&current_);
  }

  void finish_locked(const grpc::Status& s) {
    if (finished_) return;
    finished_ = true;
    if (writing_) {  // Finish only once the write in flight is done
      deferred_finish_ = true;
      finish_status_ = s;
      return;
    }
    Finish(s);
  }

  HvcastServiceImpl& service_;
  std::shared_ptr<ServedScene> scene_;
  std::vector<RenderRequest> frames_;
  JpegOptions jpeg_;
  std::unique_ptr<AudioStream> audio_;
  double t0_, t1_;
  std::int64_t audio_samples_ = 0, audio_packets_ = 0, audio_done_ = 0;

  std::mutex mutex_;
  std::size_t next_ = 0;
  bool in_pipeline_ = false, writing_ = false, finished_ = false, done_ = false;
  bool deferred_finish_ = false;
  grpc::Status finish_status_;
  std::deque<hvcast::v1::SequenceItem> queue_;
  hvcast::v1::SequenceItem current_;
};

}  // namespace

grpc::ServerWriteReactor<hvcast::v1::SequenceItem>* HvcastServiceImpl::RenderSequence(
    grpc::CallbackServerContext* ctx, const hvcast::v1::SequenceRequest* request) {
  auto refuse = [&](const grpc::Status& s) {
    ++metrics_.requests_refused;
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
  const Scene& scene = *(*served)->scene;
  if (auto s = check_time(scene, request->time_from(), "time_from"); !s.ok())
    return refuse(to_grpc(s));
  if (auto s = check_time(scene, request->time_to(), "time_to"); !s.ok()) return refuse(to_grpc(s));
  if (request->frame_count() < 1 || request->frame_count() > config_.max_sequence_frames) {
    return refuse(
        grpc_error(grpc::StatusCode::INVALID_ARGUMENT,
                   "frame_count must be in 1.." + std::to_string(config_.max_sequence_frames)));
  }
  if (!(std::fabs(request->orbit_deg()) <= 3600.0)) {
    return refuse(grpc_error(grpc::StatusCode::INVALID_ARGUMENT,
                             "orbit_deg must be in [-3600, 3600] degrees"));
  }
  hvcast::v1::Camera camera = request->camera();
  if (!request->has_camera()) camera.set_frame_scene(true);
  auto cam = camera_from_proto(camera, scene);
  if (!cam.ok()) return refuse(to_grpc(cam.status()));
  auto image = image_of(*request, RequestUse::kStill, config_);
  if (!image.ok()) return refuse(to_grpc(image.status()));
  if (auto s = check_frame_cost(scene, image->width, image->height, image->quality, config_,
                                backend_.kind());
      !s.ok()) {
    return refuse(to_grpc(s));
  }
  auto effects = effects_from_proto(request->effects());
  if (!effects.ok()) return refuse(to_grpc(effects.status()));
  std::unique_ptr<AudioStream> audio;
  if (!request->audio_probe().empty()) {
    if (!(request->audio_seconds() > 0.0 && request->audio_seconds() <= 600.0)) {
      return refuse(grpc_error(grpc::StatusCode::INVALID_ARGUMENT,
                               "audio_seconds must be in (0, 600] with an audio_probe"));
    }
    auto probe = find_or_parse_probe(scene, request->audio_probe());
    if (!probe.ok()) return refuse(to_grpc(probe.status().with_context("audio_probe")));
    auto stream = AudioStream::create((*served)->scene, *probe);
    if (!stream.ok()) return refuse(to_grpc(stream.status()));
    audio = std::move(stream).value();
  }
  std::vector<RenderRequest> frames;
  const int n = request->frame_count();
  for (int i = 0; i < n; ++i) {
    const double w = n > 1 ? double(i) / double(n - 1) : 0.0;
    RenderRequest r;
    r.time = request->time_from() + (request->time_to() - request->time_from()) * w;
    r.camera = orbit(*cam, request->orbit_deg() * w, 0.0);
    r.width = image->width;
    r.height = image->height;
    r.quality = image->quality;
    r.effects = *effects;
    r.priority = WorkPriority::kBatch;
    frames.push_back(r);
  }
  return new SequenceReactor(*this, *served, std::move(frames), image->jpeg, std::move(audio),
                             request->audio_seconds(), request->time_from(), request->time_to());
}

// ---------------------------------------------------------------------------------------------
// Interact: one stream of a private or shared session.

namespace {

class InteractReactor final
    : public grpc::ServerBidiReactor<hvcast::v1::ClientUpdate, hvcast::v1::ServerEvent>,
      public FrameSink {
 public:
  explicit InteractReactor(HvcastServiceImpl& service)
      : service_(service), limit_(service.config().max_updates_per_second) {
    ++service_.metrics().clients;
    StartRead(&update_);
  }

  // -- reading: updates from the client
  void OnReadDone(bool ok) override {
    if (!ok) {  // the client closed its side or went away
      end(grpc::Status::OK);
      return;
    }
    if (!limit_.allow()) {
      ++service_.metrics().requests_refused;
      end(grpc::Status(grpc::StatusCode::RESOURCE_EXHAUSTED,
                       "more than " + std::to_string(service_.config().max_updates_per_second) +
                           " updates per second"));
      return;
    }
    const Status s = handle(update_);
    if (!s.ok()) {
      ++service_.metrics().requests_refused;
      end(to_grpc(s));
      return;
    }
    StartRead(&update_);
  }

  // -- FrameSink: what the session offers
  void offer_frame(const std::shared_ptr<const EncodedFrame>& frame) override {
    std::lock_guard<std::recursive_mutex> lock(mutex_);
    if (finished_) return;
    if (pending_frame_) {
      ++skipped_;  // latest frame wins: the one waiting is never sent
      ++service_.metrics().frames_skipped;
    }
    pending_frame_ = frame;
    write_next_locked();
  }
  void offer_audio(const std::shared_ptr<const StampedAudio>& audio) override {
    std::lock_guard<std::recursive_mutex> lock(mutex_);
    if (finished_) return;
    if (audio_.size() >= 50) audio_.pop_front();  // a second behind: drop the oldest
    audio_.push_back(audio);
    write_next_locked();
  }
  void offer_notice(const hvcast::v1::SessionNotice& notice) override {
    std::lock_guard<std::recursive_mutex> lock(mutex_);
    if (finished_) return;
    notices_.push_back(notice);
    write_next_locked();
  }
  bool wants_frame() override {
    std::lock_guard<std::recursive_mutex> lock(mutex_);
    return !finished_ && !pending_frame_;
  }
  void end(const grpc::Status& status) override {
    std::lock_guard<std::recursive_mutex> lock(mutex_);
    if (finished_) return;
    finished_ = true;
    if (writing_) {
      finish_status_ = status;  // after the write in flight completes
      finish_after_write_ = true;
    } else {
      Finish(status);
    }
  }

  // -- writing
  void OnWriteDone(bool ok) override {
    bool frame_sent = false;
    {
      std::lock_guard<std::recursive_mutex> lock(mutex_);
      writing_ = false;
      frame_sent = event_.has_frame();
      if (finish_after_write_) {
        finish_after_write_ = false;
        Finish(finish_status_);
        return;
      }
      if (!ok) {
        finished_ = true;
        Finish(grpc::Status(grpc::StatusCode::CANCELLED, "the client went away"));
        return;
      }
      write_next_locked();
    }
    if (frame_sent) {
      if (auto s = session(); s) s->sink_ready();
    }
  }
  void OnCancel() override { end(grpc::Status(grpc::StatusCode::CANCELLED, "cancelled")); }
  void OnDone() override {
    {
      std::lock_guard<std::recursive_mutex> lock(mutex_);
      finished_ = true;
    }
    std::shared_ptr<Session> s = session();
    if (s) {
      s->remove_sink(this);
      service_.sessions().release(s);
    }
    --service_.metrics().clients;
    delete this;
  }

 private:
  std::shared_ptr<Session> session() {
    std::lock_guard<std::recursive_mutex> lock(mutex_);
    return session_;
  }

  void notice(const std::string& role, const std::string& message) {
    hvcast::v1::SessionNotice n;
    auto s = session();
    n.set_session_id(s ? s->id() : "");
    n.set_role(role);
    n.set_message(message);
    offer_notice(n);
  }

  Status handle(const hvcast::v1::ClientUpdate& u) {
    if (!session()) {
      if (u.update_case() != hvcast::v1::ClientUpdate::kAttach) {
        return invalid_argument("the first update of a stream must be attach");
      }
      return attach(u.attach());
    }
    if (u.update_case() == hvcast::v1::ClientUpdate::kAttach) {
      return invalid_argument("attach: this stream is attached already");
    }
    if (u.update_case() == hvcast::v1::ClientUpdate::kDetach) {
      if (driver_) return invalid_argument("detach: only a viewer of a shared session detaches");
      return detach();
    }
    if (!driver_) {
      notice("viewer", "ignored: viewers do not drive the session (send detach for your own view)");
      return ok_status();
    }
    return session()->apply(u);
  }

  Status attach(const hvcast::v1::Attach& a) {
    if (!a.session_id().empty()) {
      HVC_ASSIGN_OR_RETURN(SessionRole role, service_.sessions().join(a.session_id(), a.token()));
      driver_ = role.presenter;
      set_session(role.session);
      notice(driver_ ? "presenter" : "viewer", "joined shared session");
      return ok_status();
    }
    HVC_ASSIGN_OR_RETURN(auto served, service_.scenes().find(a.scene()));
    SessionView view;
    const Scene& scene = *served->scene;
    HVC_RETURN_IF_ERROR(check_time(scene, a.time(), "attach.time"));
    view.time = a.time();
    hvcast::v1::Camera camera = a.camera();
    if (!a.has_camera()) camera.set_frame_scene(true);
    HVC_ASSIGN_OR_RETURN(view.camera, camera_from_proto(camera, scene, "attach.camera"));
    HVC_ASSIGN_OR_RETURN(
        view.image,
        session_image_from_proto(a.has_image() ? &a.image() : nullptr, scene, service_.config(),
                                 served->renderer->backend().kind(), "attach.image"));
    HVC_ASSIGN_OR_RETURN(auto s, service_.sessions().create_private(served, view));
    if (a.audio() || !a.probe().empty()) {
      std::string probe = a.probe();
      if (probe.empty()) {
        if (scene.probes.empty()) return not_found("attach.audio: scene has no probe");
        probe = scene.probes.front().id;
      }
      const Status audio = s->set_audio_probe(probe);
      if (!audio.ok()) {
        service_.sessions().release(s);
        return audio.with_context("attach.probe");
      }
    }
    driver_ = true;
    set_session(s);
    notice("private", "session started");
    return ok_status();
  }

  Status detach() {
    auto shared = session();
    SessionView view = shared->view();
    HVC_ASSIGN_OR_RETURN(auto own, service_.sessions().create_private(shared->scene(), view));
    shared->remove_sink(this);
    {
      std::lock_guard<std::recursive_mutex> lock(mutex_);
      session_ = own;
    }
    driver_ = true;
    own->add_sink(this);
    notice("detached", "your own view from now on");
    own->sink_ready();
    return ok_status();
  }

  void set_session(std::shared_ptr<Session> s) {
    {
      std::lock_guard<std::recursive_mutex> lock(mutex_);
      session_ = s;
    }
    s->add_sink(this);
    s->sink_ready();
  }

  void write_next_locked() {
    if (writing_ || finished_) return;
    event_.Clear();
    if (!notices_.empty()) {
      *event_.mutable_notice() = notices_.front();
      notices_.pop_front();
    } else if (!audio_.empty()) {
      fill_audio(*audio_.front(), event_.mutable_audio());
      audio_.pop_front();
      ++service_.metrics().audio_packets_sent;
    } else if (pending_frame_) {
      fill_frame(*pending_frame_, ++sent_, skipped_, event_.mutable_frame());
      pending_frame_.reset();
      ++service_.metrics().frames_sent;
    } else {
      return;
    }
    writing_ = true;
    StartWrite(&event_);
  }

  HvcastServiceImpl& service_;
  RateLimit limit_;
  hvcast::v1::ClientUpdate update_;
  bool driver_ = false;  // touched by the read side only

  std::recursive_mutex mutex_;
  std::shared_ptr<Session> session_;
  std::shared_ptr<const EncodedFrame> pending_frame_;
  std::deque<std::shared_ptr<const StampedAudio>> audio_;
  std::deque<hvcast::v1::SessionNotice> notices_;
  hvcast::v1::ServerEvent event_;  // the message being written; lives until OnWriteDone
  bool writing_ = false, finished_ = false, finish_after_write_ = false;
  grpc::Status finish_status_;
  std::uint64_t sent_ = 0, skipped_ = 0;
};

}  // namespace

grpc::ServerBidiReactor<hvcast::v1::ClientUpdate, hvcast::v1::ServerEvent>*
HvcastServiceImpl::Interact(grpc::CallbackServerContext* ctx) {
  if (auto s = authorize(ctx); !s.ok()) {
    class Refused final
        : public grpc::ServerBidiReactor<hvcast::v1::ClientUpdate, hvcast::v1::ServerEvent> {
     public:
      explicit Refused(const grpc::Status& s) { Finish(s); }
      void OnDone() override { delete this; }
    };
    return new Refused(s);
  }
  return new InteractReactor(*this);
}

}  // namespace hvc::server
