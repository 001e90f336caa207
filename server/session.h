// Sessions: what one interactive view is (scene, time, camera, image, effects, play rate, audio
// probe) and the frames and audio it produces for the streams attached to it (its sinks).
//
// A private session has one sink, its driver. A shared session (a classroom) has a presenter,
// who drives, and viewers, who receive the same frames, rendered and encoded once. Scheduling:
// - a frame is rendered only when the state changed (or a refinement is due) and some sink
//   wants one; at most `pipeline_depth` frames of a session are in the pipeline at once;
// - sinks keep only the newest frame behind their one write in flight (latest frame wins; the
//   frames they never sent are counted as skipped), so a slow viewer slows no one;
// - while the camera moves, frames use the interactive preset; once it has been still for
//   refine_after_ms, one FINAL frame follows;
// - audio packets (20 ms) are produced on the wall clock for sessions with a probe.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include <grpcpp/support/status.h>

#include <condition_variable>
#include <thread>

#include "core/audio/probe_sonifier.h"
#include "hvcast/v1/service.pb.h"
#include "server/device_pool.h"
#include "server/frame_pipeline.h"
#include "server/request_mapping.h"

namespace hvc::server {

struct StampedAudio {
  hvc::AudioPacket packet;
  std::string probe;
  int pre_skip = 0;
};

class FrameSink {
 public:
  virtual ~FrameSink() = default;
  virtual void offer_frame(const std::shared_ptr<const EncodedFrame>& frame) = 0;
  virtual void offer_audio(const std::shared_ptr<const StampedAudio>& audio) = 0;
  virtual void offer_notice(const hvcast::v1::SessionNotice& notice) = 0;
  // Something the session could not do for the client (a frame that failed to render).
  virtual void offer_error(const hvcast::v1::UpdateError& error) = 0;
  // Another stream took over as presenter: this one watches from now on.
  virtual void demote(const std::string& why) = 0;
  // True when a frame offered now would be sent without replacing one still waiting.
  virtual bool wants_frame() = 0;
  // The server ends the stream (shutdown).
  virtual void end(const grpc::Status& status) = 0;
};

class Session : public std::enable_shared_from_this<Session> {
 public:
  using Clock = std::chrono::steady_clock;

  Session(std::string id, bool shared, std::shared_ptr<ServedScene> scene, SessionView view,
          FramePipeline& pipeline, Metrics& metrics, const ServerConfig& config,
          DevicePool::Lease device = {});

  const std::string& id() const { return id_; }
  bool shared() const { return shared_; }
  const std::shared_ptr<ServedScene>& scene() const { return scene_; }
  SessionView view() const;

  // A driver's update (validated; an error names the field and changes nothing).
  Status apply(const hvcast::v1::ClientUpdate& update);
  // Streams the probe (a scene probe id or bond:/ray: text); empty turns audio off.
  Status set_audio_probe(const std::string& probe);

  void add_sink(FrameSink* sink);
  void remove_sink(FrameSink* sink);
  int sink_count() const;
  // Tells every sink but `except` (which may be null) that a presenter came or went.
  void announce_presenter(bool present, const std::string& message, const FrameSink* except);
  // A sink finished a write: it may want the next frame. Posted, not run here: a write's
  // completion can come on the thread that offered the frame, inside the session's own work, so
  // the session is never re-entered; the scheduler runs what was posted (run_posted) at once.
  void sink_ready();
  void run_posted();
  // What the session calls to have the scheduler run its posted events soon.
  void set_wake(std::function<void()> wake) { wake_ = std::move(wake); }
  // Wall-clock work: playback, refinement, audio. Called every few milliseconds.
  void tick(Clock::time_point now);
  void end_all(const grpc::Status& status);
  Clock::time_point idle_since() const;

 private:
  void maybe_render();
  // The next frame's job where one is due (under the lock); submitted by maybe_render after.
  bool next_job(FramePipeline::Job& job);
  void deliver(std::uint64_t render_sequence, StatusOr<std::shared_ptr<EncodedFrame>> frame);

  const std::string id_;
  const bool shared_;
  std::shared_ptr<ServedScene> scene_;
  RenderPlacement placement_;  // where its frames render, for its whole life

  FramePipeline& pipeline_;
  Metrics& metrics_;
  const ServerConfig& config_;

  static constexpr unsigned kPostedSinkReady = 1;
  std::atomic<unsigned> posted_{0};  // events for run_posted
  std::function<void()> wake_;       // set once, before any sink attaches

  // Guards the state below. Never held while the session calls back into itself (posted
  // events, maybe_render's submission outside it); held while offering to sinks, which lock
  // their own after it (the one lock order: session, then stream).
  mutable std::mutex mutex_;
  SessionView view_;
  std::vector<FrameSink*> sinks_;
  bool dirty_ = true;                            // state changed since the last frame submitted
  bool refined_ = false;                         // a FINAL frame of the current state was submitted
  int in_flight_ = 0;                            // submitted, not yet delivered
  int rendering_ = 0;                            // submitted, not yet ray cast
  std::uint64_t submitted_ = 0, delivered_ = 0;  // render sequence numbers
  std::uint64_t update_sequence_ = 0;
  std::int64_t update_client_time_us_ = 0;
  Clock::time_point last_change_, last_tick_, idle_since_;
  std::unique_ptr<AudioStream> audio_;
  std::string audio_probe_;
  Clock::time_point audio_start_;
  std::uint64_t audio_sent_ = 0;
};

struct SessionRole {
  std::shared_ptr<Session> session;
  bool presenter = false;
};

// Who asks (the peer's host, port left out), so that sessions nobody joined count against
// whoever made them.
std::string client_host(const std::string& peer);

// Who a CreateSession is for: the peer's host, and the browser a gateway calls for when the call
// names one (`hvcast-on-behalf-of` metadata: the browser's address, hvcast-web sends it), so that
// every user behind one gateway has a quota of their own. A host's calls for others are bounded
// together too (ServerConfig::max_unattached_per_host), so naming made-up browsers gains little.
struct Creator {
  std::string host;
  std::string key;  // host, or "host for BROWSER"
};
// `on_behalf_of`: the metadata's value, empty where absent. Refused (naming the metadata) when it
// is longer than 64 bytes or not printable ASCII.
StatusOr<Creator> creator_of(const std::string& peer, std::string_view on_behalf_of);

class SessionManager {
 public:
  SessionManager(FramePipeline& pipeline, Metrics& metrics, const ServerConfig& config,
                 DevicePool& devices);
  ~SessionManager();

  StatusOr<std::shared_ptr<Session>> create_private(std::shared_ptr<ServedScene> scene,
                                                    SessionView view);
  // A shared session for `creator`: refused past ServerConfig::max_unattached_per_client
  // sessions of theirs that nobody has joined yet (and max_unattached_per_host of their host's);
  // one nobody joins within unattached_session_ms ends.
  StatusOr<hvcast::v1::SessionTokens> create_shared(std::shared_ptr<ServedScene> scene,
                                                    SessionView view, const Creator& creator);
  // Joins a shared session: the presenter token drives, the viewer token watches. One stream
  // presents at a time: a second presenter is refused unless it takes over, and then the one it
  // replaces is demoted to a viewer and told.
  StatusOr<SessionRole> join(const std::string& id, const std::string& token, bool take_over,
                             FrameSink* sink);
  // The presenting stream `sink` ended: the viewers are told.
  void presenter_left(const std::shared_ptr<Session>& session, FrameSink* sink);
  // Drops a private session when its stream ends (shared ones end when idle for a minute).
  void release(const std::shared_ptr<Session>& session);

  int session_count() const;
  int shared_count() const;
  void stop(const grpc::Status& status);  // ends every stream; the scheduler stops

 private:
  struct Shared {
    std::shared_ptr<Session> session;
    std::string presenter_token, viewer_token;
    Creator creator;
    Session::Clock::time_point created;
    bool joined = false;             // any stream attached since it was made
    FrameSink* presenter = nullptr;  // the presenting stream, while one is attached
  };
  void schedule_loop();
  void post_wake();  // a session posted an event
  Status check_capacity() const;

  DevicePool& devices_;
  FramePipeline& pipeline_;
  Metrics& metrics_;
  const ServerConfig& config_;
  mutable std::mutex mutex_;
  std::map<std::string, std::shared_ptr<Session>> private_;
  std::map<std::string, Shared> shared_;
  bool stopping_ = false;
  std::atomic<bool> posted_{false};
  std::condition_variable wake_;
  std::thread scheduler_;
};

std::string random_token();

}  // namespace hvc::server
