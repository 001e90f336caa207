// What waits to be written to one browser tab, while its previous message is still on the way.
// Latest frame wins, as the server does toward its gRPC streams: a frame replaces the frame not
// yet sent (the tab is shown the newest view, never a backlog). Audio and notices keep their
// order; audio beyond a bound (a tab that cannot keep up for a second) drops its oldest packet,
// since late sound is worse than a gap. Everything waiting is bounded in count and bytes: a push
// beyond either bound is refused, and the tab, which has stopped reading, is closed. Not
// thread-safe: it lives on the tab's strand.
#pragma once

#include <cstdint>
#include <deque>
#include <optional>
#include <utility>

#include "client/web/wire.h"

namespace hvc::web {

class TabOutbox {
 public:
  explicit TabOutbox(std::size_t max_audio = 50, std::size_t max_messages = 256,
                     std::size_t max_bytes = std::size_t(8) << 20)
      : max_audio_(max_audio), max_messages_(max_messages), max_bytes_(max_bytes) {}

  // False, leaving the outbox as it was, when `m` would take it past its bounds.
  [[nodiscard]] bool push(TabMessage m) {
    const bool replaces_frame = m.is_frame && has_frame();
    const bool drops_audio = m.is_audio && audio_waiting_ >= max_audio_;
    const std::size_t count_after = queue_.size() + (replaces_frame || drops_audio ? 0 : 1);
    if (count_after > max_messages_ || bytes_ + m.bytes.size() > max_bytes_ + replaced_bytes(m)) {
      return false;
    }
    if (m.is_frame) {
      for (auto it = queue_.begin(); it != queue_.end(); ++it) {
        if (it->is_frame) {
          bytes_ -= it->bytes.size();
          queue_.erase(it);
          ++frames_dropped_;
          break;  // at most one frame waits
        }
      }
    } else if (m.is_audio && ++audio_waiting_ > max_audio_) {
      for (auto it = queue_.begin(); it != queue_.end(); ++it) {
        if (it->is_audio) {
          bytes_ -= it->bytes.size();
          queue_.erase(it);
          --audio_waiting_;
          ++audio_dropped_;
          break;
        }
      }
    }
    bytes_ += m.bytes.size();
    queue_.push_back(std::move(m));
    return true;
  }

  std::optional<TabMessage> pop() {
    if (queue_.empty()) return std::nullopt;
    TabMessage m = std::move(queue_.front());
    queue_.pop_front();
    bytes_ -= m.bytes.size();
    if (m.is_audio) --audio_waiting_;
    return m;
  }

  bool empty() const { return queue_.empty(); }
  std::size_t size() const { return queue_.size(); }
  std::size_t bytes() const { return bytes_; }
  void clear() {
    queue_.clear();
    bytes_ = audio_waiting_ = 0;
  }
  std::uint64_t frames_dropped() const { return frames_dropped_; }
  std::uint64_t audio_dropped() const { return audio_dropped_; }

 private:
  bool has_frame() const {
    for (const auto& q : queue_) {
      if (q.is_frame) return true;
    }
    return false;
  }
  // The bytes that pushing `m` takes out (the frame it replaces, the audio packet it drops).
  std::size_t replaced_bytes(const TabMessage& m) const {
    const bool frame = m.is_frame;
    if (!frame && !(m.is_audio && audio_waiting_ >= max_audio_)) return 0;
    for (const auto& q : queue_) {
      if (frame ? q.is_frame : q.is_audio) return q.bytes.size();
    }
    return 0;
  }

  std::size_t max_audio_, max_messages_, max_bytes_;
  std::size_t bytes_ = 0;
  std::deque<TabMessage> queue_;
  std::size_t audio_waiting_ = 0;
  std::uint64_t frames_dropped_ = 0, audio_dropped_ = 0;
};

}  // namespace hvc::web
