#include "client/web/tab_outbox.h"

#include <gtest/gtest.h>

namespace hvc::web {
namespace {

TabMessage frame(const std::string& id) {
  TabMessage m;
  m.binary = m.is_frame = true;
  m.bytes = id;
  return m;
}
TabMessage audio(const std::string& id) {
  TabMessage m;
  m.binary = m.is_audio = true;
  m.bytes = id;
  return m;
}

TEST(TabOutbox, ANewFrameReplacesTheFrameNotYetSent) {
  TabOutbox box;
  ASSERT_TRUE(box.push(frame("f1")));
  ASSERT_TRUE(box.push(text_message("notice")));
  ASSERT_TRUE(box.push(frame("f2")));
  ASSERT_TRUE(box.push(frame("f3")));
  EXPECT_EQ(box.frames_dropped(), 2u);
  ASSERT_EQ(box.size(), 2u);
  EXPECT_EQ(box.pop()->bytes, "notice");
  EXPECT_EQ(box.pop()->bytes, "f3");
  EXPECT_FALSE(box.pop().has_value());
}

TEST(TabOutbox, AudioBeyondItsBoundDropsTheOldestPacketAndNoticesAreNeverDropped) {
  TabOutbox box(3);
  for (int i = 0; i < 5; ++i) {
    ASSERT_TRUE(box.push(audio("a" + std::to_string(i))));
    ASSERT_TRUE(box.push(text_message("n" + std::to_string(i))));
  }
  EXPECT_EQ(box.audio_dropped(), 2u);
  std::vector<std::string> order;
  while (auto m = box.pop()) order.push_back(m->bytes);
  EXPECT_EQ(order, (std::vector<std::string>{"n0", "n1", "a2", "n2", "a3", "n3", "a4", "n4"}));
}

TEST(TabOutbox, APushBeyondTheCountOrByteBoundIsRefusedAndLeavesTheOutboxAsItWas) {
  TabOutbox box(/*max_audio=*/50, /*max_messages=*/3, /*max_bytes=*/10);
  ASSERT_TRUE(box.push(text_message("n0")));
  ASSERT_TRUE(box.push(text_message("n1")));
  ASSERT_TRUE(box.push(frame("f0")));
  EXPECT_FALSE(box.push(text_message("n2"))) << "a fourth message is over the count";
  EXPECT_TRUE(box.push(frame("f1"))) << "a frame that replaces the waiting one adds nothing";
  EXPECT_EQ(box.size(), 3u);
  EXPECT_EQ(box.bytes(), 6u);
  EXPECT_FALSE(box.push(frame("f2-is-long"))) << "its bytes are over the bound";
  EXPECT_EQ(box.bytes(), 6u);
  while (box.pop()) {
  }
  EXPECT_EQ(box.bytes(), 0u);
  ASSERT_TRUE(box.push(text_message("0123456789")));
  EXPECT_FALSE(box.push(text_message("x")));
  box.clear();
  EXPECT_TRUE(box.empty());
  EXPECT_EQ(box.bytes(), 0u);
}

}  // namespace
}  // namespace hvc::web
