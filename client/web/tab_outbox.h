// What waits to be written to one browser tab, while its previous message is still on the way.
// Latest frame wins, as the server does toward its gRPC streams: a frame replaces the frame not
// yet sent (the tab is shown the newest view, never a backlog). Audio and notices keep their
// order; audio beyond a bound (a tab that cannot keep up for a second) drops its oldest packet,
// since late sound is worse than a gap. Not thread-safe: it lives on the tab's strand.
#pragma once

#include <cstdint>
#include <deque>
#include <optional>
#include <utility>

#include "client/web/wire.h"

namespace hvc::web {

class TabOutbox {
 public:
  explicit TabOutbox(std::size_t max_audio = 50) : max_audio_(max_audio) {}

  void push(TabMessage m) {
    if (m.is_frame) {
      for (auto it = queue_.begin(); it != queue_.end(); ++it) {
        if (it->is_frame) {
          queue_.erase(it);
          ++frames_dropped_;
          break;  // at most one frame waits
        }
      }
    } else if (m.is_audio && ++audio_waiting_ > max_audio_) {
      for (auto it = queue_.begin(); it != queue_.end(); ++it) {
        if (it->is_audio) {
          queue_.erase(it);
          --audio_waiting_;
          ++audio_dropped_;
          break;
        }
      }
    }
    queue_.push_back(std::move(m));
  }

  std::optional<TabMessage> pop() {
    if (queue_.empty()) return std::nullopt;
    TabMessage m = std::move(queue_.front());
    queue_.pop_front();
    if (m.is_audio) --audio_waiting_;
    return m;
  }

  bool empty() const { return queue_.empty(); }
  std::size_t size() const { return queue_.size(); }
  std::uint64_t frames_dropped() const { return frames_dropped_; }
  std::uint64_t audio_dropped() const { return audio_dropped_; }

 private:
  std::size_t max_audio_;
  std::deque<TabMessage> queue_;
  std::size_t audio_waiting_ = 0;
  std::uint64_t frames_dropped_ = 0, audio_dropped_ = 0;
};

}  // namespace hvc::web
