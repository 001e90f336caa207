// The streaming engine every server-streaming RPC writes through: one write in flight at a
// time (gRPC's rule; the item lives here until its write completes), Finish exactly once and
// only after that write, and three queues in the order they are sent:
// - control items (notices, errors) first, in order, bounded: a client that provokes errors
//   faster than it reads them loses the oldest, never grows the server's memory;
// - ordered items (audio packets, a sequence's frames), in order, optionally bounded the same
//   way (live audio a second behind drops its oldest packet);
// - the latest item (a live session's frame): an offer replaces the one still waiting, which is
//   counted as skipped, so a slow client never grows a queue and always gets the newest view.
// A stream ends in one of two ways: finish() at once, dropping what waits (cancel, a failed
// write, an error), or close() after the control items already queued (a client that half-closes
// still learns of the errors its last updates caused).
//
// Not thread-safe by itself: the reactor that owns it holds its own mutex around every call.
// The reactor supplies how an item is written and how the stream is finished.
#pragma once

#include <grpcpp/support/status.h>

#include <cstddef>
#include <deque>
#include <functional>
#include <optional>
#include <utility>

namespace hvc::server {

template <typename Item>
class StreamOutbox {
 public:
  using StartWrite = std::function<void(Item&)>;
  using Finish = std::function<void(const grpc::Status&)>;

  // 0 for a bound means unbounded.
  StreamOutbox(StartWrite start_write, Finish finish, std::size_t max_control = 32,
               std::size_t max_ordered = 0)
      : start_write_(std::move(start_write)),
        finish_(std::move(finish)),
        max_control_(max_control),
        max_ordered_(max_ordered) {}

  void push_control(Item item) { push(control_, max_control_, std::move(item)); }
  void push_ordered(Item item) { push(ordered_, max_ordered_, std::move(item)); }
  // Returns true when it replaced an item that was still waiting (a skipped frame).
  bool offer_latest(Item item) {
    if (finished_ || closing_) return false;
    const bool replaced = latest_.has_value();
    latest_ = std::move(item);
    pump();
    return replaced;
  }
  bool latest_waiting() const { return latest_.has_value(); }
  bool writing() const { return writing_; }
  // Finished or closing: nothing but control items is taken any more.
  bool finished() const { return finished_ || closing_; }
  // Nothing waiting and nothing being written.
  bool drained() const { return !writing_ && control_.empty() && ordered_.empty() && !latest_; }
  // Items dropped from the bounded queues since the stream began.
  std::size_t dropped() const { return dropped_; }
  // The item being written (valid between its StartWrite and write_done).
  Item& in_flight() { return current_; }

  // Starts the next write when none is in flight.
  void pump() {
    if (writing_ || finished_) return;
    if (closing_ && control_.empty()) {
      finish(close_status_);
      return;
    }
    std::deque<Item>* from = !control_.empty()   ? &control_
                             : !ordered_.empty() ? &ordered_
                                                 : nullptr;
    if (from != nullptr) {
      current_ = std::move(from->front());
      from->pop_front();
    } else if (latest_) {
      current_ = std::move(*latest_);
      latest_.reset();
    } else {
      return;
    }
    writing_ = true;
    start_write_(current_);
  }

  // The write in flight completed (ok false: the client is gone, and the stream ends).
  void write_done(bool ok) {
    writing_ = false;
    if (finish_pending_) {
      finish_pending_ = false;
      finish_(finish_status_);
      return;
    }
    if (!ok) {
      finish(grpc::Status(grpc::StatusCode::CANCELLED, "the client went away"));
      return;
    }
    pump();
  }

  // Ends the stream with `status`, once: now, or when the write in flight completes. Whatever
  // is still queued is not sent.
  void finish(const grpc::Status& status) {
    if (finished_) return;
    finished_ = true;
    control_.clear();
    ordered_.clear();
    latest_.reset();
    if (writing_) {
      finish_pending_ = true;
      finish_status_ = status;
      return;
    }
    finish_(status);
  }

  // Ends the stream with `status` once the control items already queued are written; frames and
  // audio still waiting are not sent, and no new ones are taken.
  void close(const grpc::Status& status) {
    if (finished_ || closing_) return;
    closing_ = true;
    close_status_ = status;
    ordered_.clear();
    latest_.reset();
    pump();
  }

 private:
  void push(std::deque<Item>& queue, std::size_t bound, Item item) {
    if (finished_ || (closing_ && &queue != &control_)) return;
    if (bound > 0 && queue.size() >= bound) {
      queue.pop_front();
      ++dropped_;
    }
    queue.push_back(std::move(item));
    pump();
  }

  StartWrite start_write_;
  Finish finish_;
  const std::size_t max_control_, max_ordered_;
  std::deque<Item> control_, ordered_;
  std::optional<Item> latest_;
  Item current_{};
  bool writing_ = false, finished_ = false, finish_pending_ = false, closing_ = false;
  grpc::Status finish_status_, close_status_;
  std::size_t dropped_ = 0;
};

}  // namespace hvc::server
