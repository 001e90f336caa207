// The streaming engine's rules, driven by hand: one write in flight, control before ordered before
// the latest, latest-wins, Finish once and only after the write in flight, and a close that still
// delivers the control items already queued.
#include "server/stream_outbox.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace hvc::server {
namespace {

// Records what the outbox starts writing and how it finishes; the test completes each write.
struct Recorder {
  std::vector<std::string> written;
  std::vector<grpc::Status> finishes;
  StreamOutbox<std::string> outbox{[this](std::string& item) { written.push_back(item); },
                                   [this](const grpc::Status& s) { finishes.push_back(s); }, 2, 2};
};

TEST(StreamOutbox, WritesOneAtATimeControlFirstThenOrderedThenTheLatest) {
  Recorder r;
  r.outbox.offer_latest("frame 1");  // nothing in flight: written at once
  r.outbox.offer_latest("frame 2");
  r.outbox.push_ordered("audio 1");
  r.outbox.push_control("error 1");
  EXPECT_EQ(r.written, std::vector<std::string>{"frame 1"});
  r.outbox.write_done(true);
  r.outbox.write_done(true);
  r.outbox.write_done(true);
  r.outbox.write_done(true);
  EXPECT_EQ(r.written, (std::vector<std::string>{"frame 1", "error 1", "audio 1", "frame 2"}));
  EXPECT_TRUE(r.outbox.drained());
}

TEST(StreamOutbox, AnOfferReplacesTheFrameStillWaitingAndSaysSo) {
  Recorder r;
  r.outbox.offer_latest("frame 1");
  EXPECT_FALSE(r.outbox.offer_latest("frame 2"));
  EXPECT_TRUE(r.outbox.offer_latest("frame 3"));
  r.outbox.write_done(true);
  EXPECT_EQ(r.written, (std::vector<std::string>{"frame 1", "frame 3"}));
}

TEST(StreamOutbox, BoundedQueuesLoseTheirOldestItems) {
  Recorder r;
  r.outbox.offer_latest("frame");
  for (const char* e : {"error 1", "error 2", "error 3"}) r.outbox.push_control(e);
  r.outbox.write_done(true);
  r.outbox.write_done(true);
  EXPECT_EQ(r.written, (std::vector<std::string>{"frame", "error 2", "error 3"}));
  EXPECT_EQ(r.outbox.dropped(), 1u);
}

TEST(StreamOutbox, FinishWaitsForTheWriteInFlightAndDropsWhatWaits) {
  Recorder r;
  r.outbox.offer_latest("frame");
  r.outbox.push_control("error");
  r.outbox.finish(grpc::Status(grpc::StatusCode::CANCELLED, "cancelled"));
  EXPECT_TRUE(r.finishes.empty());  // never while a write is in flight
  r.outbox.write_done(true);
  ASSERT_EQ(r.finishes.size(), 1u);
  EXPECT_EQ(r.finishes[0].error_code(), grpc::StatusCode::CANCELLED);
  EXPECT_EQ(r.written, std::vector<std::string>{"frame"});
  r.outbox.finish(grpc::Status::OK);  // once only
  EXPECT_EQ(r.finishes.size(), 1u);
}

TEST(StreamOutbox, CloseDeliversTheQueuedErrorsButNoMoreFramesOrAudio) {
  Recorder r;
  r.outbox.offer_latest("frame 1");
  r.outbox.offer_latest("frame 2");
  r.outbox.push_ordered("audio");
  r.outbox.push_control("error");
  r.outbox.close(grpc::Status::OK);
  EXPECT_TRUE(r.outbox.finished());
  EXPECT_FALSE(r.outbox.offer_latest("frame 3"));
  r.outbox.push_ordered("audio 2");
  EXPECT_TRUE(r.finishes.empty());
  r.outbox.write_done(true);  // frame 1 done: the error goes next
  EXPECT_TRUE(r.finishes.empty());
  r.outbox.write_done(true);  // the error done: the stream ends
  EXPECT_EQ(r.written, (std::vector<std::string>{"frame 1", "error"}));
  ASSERT_EQ(r.finishes.size(), 1u);
  EXPECT_TRUE(r.finishes[0].ok());
}

TEST(StreamOutbox, CloseWithNothingQueuedFinishesAtOnce) {
  Recorder r;
  r.outbox.close(grpc::Status::OK);
  ASSERT_EQ(r.finishes.size(), 1u);
  EXPECT_TRUE(r.written.empty());
}

TEST(StreamOutbox, AClientGoneDuringCloseEndsTheStreamAsCancelled) {
  Recorder r;
  r.outbox.offer_latest("frame");
  r.outbox.push_control("error");
  r.outbox.close(grpc::Status::OK);
  r.outbox.write_done(false);
  ASSERT_EQ(r.finishes.size(), 1u);
  EXPECT_EQ(r.finishes[0].error_code(), grpc::StatusCode::CANCELLED);
  EXPECT_EQ(r.written, std::vector<std::string>{"frame"});
}

}  // namespace
}  // namespace hvc::server
