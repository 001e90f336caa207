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
  box.push(frame("f1"));
  box.push(text_message("notice"));
  box.push(frame("f2"));
  box.push(frame("f3"));
  EXPECT_EQ(box.frames_dropped(), 2u);
  ASSERT_EQ(box.size(), 2u);
  EXPECT_EQ(box.pop()->bytes, "notice");
  EXPECT_EQ(box.pop()->bytes, "f3");
  EXPECT_FALSE(box.pop().has_value());
}

TEST(TabOutbox, AudioBeyondItsBoundDropsTheOldestPacketAndNoticesAreNeverDropped) {
  TabOutbox box(3);
  for (int i = 0; i < 5; ++i) {
    box.push(audio("a" + std::to_string(i)));
    box.push(text_message("n" + std::to_string(i)));
  }
  EXPECT_EQ(box.audio_dropped(), 2u);
  std::vector<std::string> order;
  while (auto m = box.pop()) order.push_back(m->bytes);
  EXPECT_EQ(order, (std::vector<std::string>{"n0", "n1", "a2", "n2", "a3", "n3", "a4", "n4"}));
}

}  // namespace
}  // namespace hvc::web
