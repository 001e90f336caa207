#include "server/session.h"

#include "server/grpc_status.h"

#include <algorithm>
#include <cmath>
#include <random>

#include "core/util/log.h"

namespace hvc::server {

namespace {
constexpr auto kAudioPacket = std::chrono::milliseconds(20);
constexpr int kAudioLead = 3;  // packets sent ahead of the wall clock (client jitter buffer)
}  // namespace

std::string random_token() {
  static thread_local std::mt19937_64 rng{std::random_device{}()};
  char buf[33];
  std::snprintf(buf, sizeof buf, "%016llx%016llx", static_cast<unsigned long long>(rng()),
                static_cast<unsigned long long>(rng()));
  return buf;
}

Session::Session(std::string id, bool shared, std::shared_ptr<ServedScene> scene, SessionView view,
                 FramePipeline& pipeline, Metrics& metrics, const ServerConfig& config,
                 DevicePool::Lease device)
    : id_(std::move(id)),
      shared_(shared),
      scene_(std::move(scene)),
      placement_(scene_, std::move(device)),
      pipeline_(pipeline),
      metrics_(metrics),
      config_(config),
      view_(std::move(view)) {
  last_change_ = last_tick_ = idle_since_ = Clock::now();
}

SessionView Session::view() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return view_;
}

Status Session::apply(const hvcast::v1::ClientUpdate& u) {
  const Scene& scene = *scene_->scene;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    switch (u.update_case()) {
      case hvcast::v1::ClientUpdate::kCamera: {
        HVC_ASSIGN_OR_RETURN(view_.camera, camera_from_proto(u.camera(), scene));
        break;
      }
      case hvcast::v1::ClientUpdate::kTime:
        HVC_RETURN_IF_ERROR(check_time(scene, u.time()));
        view_.time = u.time();
        break;
      case hvcast::v1::ClientUpdate::kPlay:
        if (!(std::fabs(u.play().rate()) <= 10.0)) {
          return invalid_argument("play.rate must be in [-10, 10] scene time per second");
        }
        view_.play_rate = u.play().rate();
        view_.loop = u.play().loop();
        break;
      case hvcast::v1::ClientUpdate::kImage: {
        HVC_ASSIGN_OR_RETURN(
            view_.image,
            session_image_from_proto(&u.image(), *scene_->scene, config_, scene_->devices->kind()));
        break;
      }
      case hvcast::v1::ClientUpdate::kEffects: {
        HVC_ASSIGN_OR_RETURN(view_.effects, effects_from_proto(u.effects()));
        break;
      }
      case hvcast::v1::ClientUpdate::kProbe:
        break;  // below, outside the lock's first part
      default:
        return invalid_argument("update: expected camera, time, play, image, effects or probe");
    }
    update_sequence_ = u.client_sequence();
    update_client_time_us_ = u.client_time_us();
    dirty_ = true;
    refined_ = false;
    last_change_ = Clock::now();
  }
  if (u.update_case() == hvcast::v1::ClientUpdate::kProbe) {
    HVC_RETURN_IF_ERROR(set_audio_probe(u.probe()));
  }
  maybe_render();
  return ok_status();
}

Status Session::set_audio_probe(const std::string& probe) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (probe.empty()) {
    audio_.reset();
    audio_probe_.clear();
    return ok_status();
  }
  HVC_ASSIGN_OR_RETURN(const ProbeTarget target, find_or_parse_probe(*scene_->scene, probe));
  HVC_ASSIGN_OR_RETURN(audio_, AudioStream::create(scene_->scene, target));
  // Measure once now: a probe that cannot be measured is refused here, not heard as silence.
  HVC_RETURN_IF_ERROR(audio_->next(view_.time).status());
  audio_probe_ = target.id;
  audio_start_ = Clock::now();
  audio_sent_ = 0;
  return ok_status();
}

void Session::add_sink(FrameSink* sink) {
  std::lock_guard<std::mutex> lock(mutex_);
  sinks_.push_back(sink);
  dirty_ = true;  // a newcomer gets a frame at once
}

void Session::remove_sink(FrameSink* sink) {
  std::lock_guard<std::mutex> lock(mutex_);
  sinks_.erase(std::remove(sinks_.begin(), sinks_.end(), sink), sinks_.end());
  if (sinks_.empty()) idle_since_ = Clock::now();
}

void Session::announce_presenter(bool present, const std::string& message,
                                 const FrameSink* except) {
  hvcast::v1::SessionNotice n;
  n.set_session_id(id_);
  n.set_role("viewer");
  n.set_message(message);
  n.set_presenter_present(present);
  std::lock_guard<std::mutex> lock(mutex_);
  for (FrameSink* s : sinks_)
    if (s != except) s->offer_notice(n);
}

int Session::sink_count() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return static_cast<int>(sinks_.size());
}

Session::Clock::time_point Session::idle_since() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return sinks_.empty() ? idle_since_ : Clock::time_point::max();
}

void Session::end_all(const grpc::Status& status) {
  std::lock_guard<std::mutex> lock(mutex_);
  for (FrameSink* s : sinks_) s->end(status);
}

void Session::maybe_render() {
  FramePipeline::Job job;
  if (!next_job(job)) return;
  // Outside the session's lock: a pipeline that is stopping completes the job at once, and its
  // completion takes the lock.
  pipeline_.submit(std::move(job));
}

bool Session::next_job(FramePipeline::Job& job) {
  std::lock_guard<std::mutex> lock(mutex_);
  // A few frames in the pipeline at most: one rendering while the previous ones encode (JPEG
  // encoding of a 1080p frame takes longer than its ray cast on a GPU).
  // One frame rendering at a time per session (more would only queue behind it and add
  // latency); up to pipeline_depth in the pipeline when encoders are the bottleneck.
  if (rendering_ > 0 || in_flight_ >= config_.pipeline_depth || sinks_.empty()) return false;
  if (!std::any_of(sinks_.begin(), sinks_.end(), [](FrameSink* s) { return s->wants_frame(); })) {
    return false;
  }
  const ImageSettings& image = view_.image;
  const QualityPreset moving = image.quality_given ? image.quality : QualityPreset::kInteractive;
  QualityPreset quality;
  if (dirty_) {
    quality = moving;
    refined_ = moving == QualityPreset::kFinal;
  } else if (!refined_ && in_flight_ == 0 &&
             Clock::now() - last_change_ >= std::chrono::milliseconds(config_.refine_after_ms)) {
    quality = QualityPreset::kFinal;
    refined_ = true;
  } else {
    return false;
  }
  dirty_ = false;
  job.renderer = placement_.renderer();
  job.request.time = view_.time;
  job.request.camera = view_.camera;
  job.request.width = image.width;
  job.request.height = image.height;
  job.request.quality = quality;
  job.request.effects = view_.effects;
  job.jpeg = image.jpeg;
  job.update_sequence = update_sequence_;
  job.update_client_time_us = update_client_time_us_;
  const std::uint64_t sequence = ++submitted_;
  ++in_flight_;
  ++rendering_;
  job.rendered = [self = shared_from_this()] {
    {
      std::lock_guard<std::mutex> guard(self->mutex_);
      --self->rendering_;
    }
    self->maybe_render();
  };
  job.done = [self = shared_from_this(), sequence](StatusOr<std::shared_ptr<EncodedFrame>> f) {
    self->deliver(sequence, std::move(f));
  };
  return true;
}

void Session::sink_ready() {
  posted_ |= kPostedSinkReady;
  if (wake_) wake_();
}

void Session::run_posted() {
  if (posted_.exchange(0) & kPostedSinkReady) maybe_render();
}

void Session::deliver(std::uint64_t sequence, StatusOr<std::shared_ptr<EncodedFrame>> frame) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    --in_flight_;
    if (!frame.ok() && frame.status().code() == StatusCode::kUnavailable) {
      // Shutting down: the streams end with the same status.
    } else if (!frame.ok()) {
      log::get("session")->warn("session {}: frame failed: {}", id_, frame.status().to_string());
      // The streams are told (an error event, the stream goes on) rather than left waiting.
      hvcast::v1::UpdateError e;
      e.set_client_sequence(update_sequence_);
      e.set_code(static_cast<int>(to_grpc(frame.status()).error_code()));
      e.set_message("frame failed: " + frame.status().message());
      for (FrameSink* s : sinks_) s->offer_error(e);
    } else if (sequence < delivered_) {
      ++metrics_.frames_skipped;  // a newer frame overtook it in the encoders
    } else {
      delivered_ = sequence;
      const std::shared_ptr<const EncodedFrame> shared = *frame;
      for (FrameSink* s : sinks_) s->offer_frame(shared);
    }
  }
  maybe_render();
}

void Session::tick(Clock::time_point now) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    const double dt = std::chrono::duration<double>(now - last_tick_).count();
    last_tick_ = now;
    if (view_.play_rate != 0.0 && dt > 0.0) {
      double t = view_.time + view_.play_rate * dt;
      if (t > 1.0 || t < 0.0) {
        if (view_.loop) {
          t = t - std::floor(t);
        } else {
          t = std::clamp(t, 0.0, 1.0);
          view_.play_rate = 0.0;
        }
      }
      view_.time = t;
      dirty_ = true;
      last_change_ = now;
    }
    if (audio_ && !sinks_.empty()) {
      const auto elapsed = now - audio_start_;
      std::uint64_t due = static_cast<std::uint64_t>(elapsed / kAudioPacket) + kAudioLead;
      if (due > audio_sent_ + 25) {  // stalled for half a second: resume on the wall clock
        audio_sent_ = due - kAudioLead;
      }
      while (audio_sent_ < due) {
        auto packet = audio_->next(view_.time);
        ++audio_sent_;
        if (!packet.ok()) {
          hvcast::v1::SessionNotice n;
          n.set_session_id(id_);
          n.set_message("audio stopped: " + packet.status().message());
          for (FrameSink* s : sinks_) s->offer_notice(n);
          audio_.reset();
          break;
        }
        auto stamped = std::make_shared<StampedAudio>();
        stamped->packet = std::move(packet).value();
        stamped->probe = audio_probe_;
        stamped->pre_skip = audio_->pre_skip();
        for (FrameSink* s : sinks_) s->offer_audio(stamped);
      }
    }
  }
  maybe_render();
}

SessionManager::SessionManager(FramePipeline& pipeline, Metrics& metrics,
                               const ServerConfig& config, DevicePool& devices)
    : devices_(devices), pipeline_(pipeline), metrics_(metrics), config_(config) {
  scheduler_ = std::thread([this] { schedule_loop(); });
}

SessionManager::~SessionManager() {
  stop(grpc::Status(grpc::StatusCode::UNAVAILABLE, "server shutting down"));
}

Status SessionManager::check_capacity() const {
  if (static_cast<int>(private_.size() + shared_.size()) >= config_.max_sessions) {
    return resource_exhausted("the server has its maximum of " +
                              std::to_string(config_.max_sessions) + " sessions");
  }
  return ok_status();
}

StatusOr<std::shared_ptr<Session>> SessionManager::create_private(
    std::shared_ptr<ServedScene> scene, SessionView view) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (stopping_) return unavailable("server shutting down");
  HVC_RETURN_IF_ERROR(check_capacity());
  const std::vector<bool> warm = scene->devices_holding();
  auto s = std::make_shared<Session>(random_token(), false, std::move(scene), std::move(view),
                                     pipeline_, metrics_, config_, devices_.place_session(warm));
  s->set_wake([this] { post_wake(); });
  private_[s->id()] = s;
  return s;
}

std::string client_host(const std::string& peer) {
  const auto colon = peer.rfind(':');
  const auto scheme = peer.find(':');
  return colon != std::string::npos && colon != scheme ? peer.substr(0, colon) : peer;
}

StatusOr<Creator> creator_of(const std::string& peer, std::string_view on_behalf_of) {
  Creator c;
  c.host = client_host(peer);
  c.key = c.host;
  if (on_behalf_of.empty()) return c;
  bool printable = on_behalf_of.size() <= 64;
  for (char ch : on_behalf_of) printable = printable && ch >= 0x20 && ch <= 0x7e;
  if (!printable) {
    return invalid_argument(
        "hvcast-on-behalf-of metadata: at most 64 printable ASCII characters (a browser's "
        "address)");
  }
  c.key += " for " + std::string(on_behalf_of);
  return c;
}

StatusOr<hvcast::v1::SessionTokens> SessionManager::create_shared(
    std::shared_ptr<ServedScene> scene, SessionView view, const Creator& creator) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (stopping_) return unavailable("server shutting down");
  HVC_RETURN_IF_ERROR(check_capacity());
  int unjoined = 0, unjoined_of_host = 0;
  for (const auto& [id, s] : shared_) {
    unjoined += !s.joined && s.creator.key == creator.key;
    unjoined_of_host += !s.joined && s.creator.host == creator.host;
  }
  if (unjoined_of_host >= config_.max_unattached_per_host) {
    return resource_exhausted("CreateSession: " + std::to_string(unjoined_of_host) +
                              " shared sessions made from " + creator.host +
                              " have not been joined yet (the most for one host is " +
                              std::to_string(config_.max_unattached_per_host) + ")");
  }
  if (unjoined >= config_.max_unattached_per_client) {
    return resource_exhausted("CreateSession: " + std::to_string(unjoined) +
                              " shared sessions of yours have not been joined yet (the most is " +
                              std::to_string(config_.max_unattached_per_client) +
                              "); attach to one, or wait: one nobody joins ends after " +
                              std::to_string(config_.unattached_session_ms / 1000) + " s");
  }
  Shared entry;
  entry.creator = creator;
  entry.created = Session::Clock::now();
  // Behind a proxy the id starts with this replica's name, which routes every call of the
  // session here (deploy/nginx/README.md).
  const std::string id =
      config_.replica_id.empty() ? random_token() : config_.replica_id + "." + random_token();
  const std::vector<bool> warm = scene->devices_holding();
  entry.session = std::make_shared<Session>(id, true, std::move(scene), std::move(view), pipeline_,
                                            metrics_, config_, devices_.place_session(warm));
  entry.session->set_wake([this] { post_wake(); });
  entry.presenter_token = random_token();
  entry.viewer_token = random_token();
  hvcast::v1::SessionTokens t;
  t.set_session_id(entry.session->id());
  t.set_presenter_token(entry.presenter_token);
  t.set_viewer_token(entry.viewer_token);
  log::get("session")->info("shared session {} on scene '{}'", entry.session->id(),
                            entry.session->scene()->scene->name);
  shared_[entry.session->id()] = std::move(entry);
  return t;
}

StatusOr<SessionRole> SessionManager::join(const std::string& id, const std::string& token,
                                           bool take_over, FrameSink* sink) {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto it = shared_.find(id);
  if (it == shared_.end())
    return not_found("attach.session_id: no shared session " + quote_input(id));
  Shared& s = it->second;
  if (token != s.presenter_token && token != s.viewer_token) {
    return permission_denied("attach.token: not a token of session " + quote_input(id));
  }
  if (s.session->sink_count() >= config_.max_viewers) {
    return resource_exhausted("session " + quote_input(id) + " has its maximum of " +
                              std::to_string(config_.max_viewers) + " viewers");
  }
  const bool presenter = token == s.presenter_token;
  if (presenter && s.presenter != nullptr) {
    if (!take_over) {
      return failed_precondition("attach: session " + quote_input(id) +
                                 " has a presenter already; set attach.take_over to take over");
    }
    // Under the manager's lock the replaced stream is still alive: its end goes through
    // presenter_left, which takes this lock first.
    s.presenter->demote("another connection took over as presenter");
  }
  s.joined = true;
  if (presenter) s.presenter = sink;
  return SessionRole{s.session, presenter};
}

void SessionManager::presenter_left(const std::shared_ptr<Session>& session, FrameSink* sink) {
  if (!session || !session->shared()) return;
  std::lock_guard<std::mutex> lock(mutex_);
  const auto it = shared_.find(session->id());
  if (it == shared_.end() || it->second.presenter != sink) return;
  it->second.presenter = nullptr;
  session->announce_presenter(false,
                              "the presenter left: the view stays as it was until a presenter "
                              "joins again",
                              sink);
}

void SessionManager::release(const std::shared_ptr<Session>& session) {
  if (!session || session->shared()) return;
  std::lock_guard<std::mutex> lock(mutex_);
  private_.erase(session->id());
}

int SessionManager::session_count() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return static_cast<int>(private_.size() + shared_.size());
}

int SessionManager::shared_count() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return static_cast<int>(shared_.size());
}

void SessionManager::stop(const grpc::Status& status) {
  std::vector<std::shared_ptr<Session>> all;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (stopping_ && !scheduler_.joinable()) return;
    stopping_ = true;
    for (auto& [id, s] : private_) all.push_back(s);
    for (auto& [id, s] : shared_) all.push_back(s.session);
  }
  wake_.notify_all();
  if (scheduler_.joinable()) scheduler_.join();
  for (auto& s : all) s->end_all(status);
}

void SessionManager::post_wake() {
  posted_ = true;
  wake_.notify_one();
}

// Posted events at once, wall-clock work (playback, refinement, audio, expiry) every 4 ms.
void SessionManager::schedule_loop() {
  constexpr auto kTick = std::chrono::milliseconds(4);
  auto next_tick = Session::Clock::now();
  std::unique_lock<std::mutex> lock(mutex_);
  while (!stopping_) {
    wake_.wait_until(lock, next_tick, [&] { return stopping_ || posted_.load(); });
    if (stopping_) break;
    posted_ = false;
    const auto now = Session::Clock::now();
    const bool tick = now >= next_tick;
    std::vector<std::shared_ptr<Session>> all;
    for (auto& [id, s] : private_) all.push_back(s);
    for (auto it = shared_.begin(); it != shared_.end();) {
      if (tick && !it->second.joined &&
          now - it->second.created > std::chrono::milliseconds(config_.unattached_session_ms)) {
        log::get("session")->info("shared session {} ended: nobody joined it", it->first);
        it = shared_.erase(it);
        continue;
      }
      const auto idle = it->second.session->idle_since();
      if (tick && idle != Session::Clock::time_point::max() &&
          now - idle > std::chrono::milliseconds(config_.shared_idle_ms)) {
        log::get("session")->info("shared session {} ended: nobody attached for {} s", it->first,
                                  config_.shared_idle_ms / 1000);
        it = shared_.erase(it);
        continue;
      }
      all.push_back(it->second.session);
      ++it;
    }
    lock.unlock();
    for (auto& s : all) s->run_posted();
    if (tick) {
      for (auto& s : all) s->tick(now);
      next_tick = now + kTick;
    }
    lock.lock();
  }
}

}  // namespace hvc::server
