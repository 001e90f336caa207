// Every fuzz seed (tests/data/fuzz/TARGET/) and every input a fuzzer ever found that broke
// something (tests/data/fuzz-regressions/TARGET/) through its target's body, in the ordinary
// build: the inputs that once crashed stay fixed.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <vector>

#include "fuzz/fuzz_bodies.h"
#include "test_support.h"

namespace hvc {
namespace {

using Body = void (*)(const std::uint8_t*, std::size_t);

int replay(const std::string& folder, Body body) {
  int inputs = 0;
  if (!std::filesystem::is_directory(folder)) return 0;
  for (const auto& entry : std::filesystem::directory_iterator(folder)) {
    if (!entry.is_regular_file()) continue;
    std::ifstream in(entry.path(), std::ios::binary);
    const std::vector<char> bytes((std::istreambuf_iterator<char>(in)),
                                  std::istreambuf_iterator<char>());
    SCOPED_TRACE(entry.path().string());
    body(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
    ++inputs;
  }
  return inputs;
}

void replay_target(const std::string& target, Body body) {
  const int seeds = replay(testing::test_data("fuzz/" + target), body);
  EXPECT_GT(seeds, 0) << "no seed corpus for " << target;
  replay(testing::test_data("fuzz-regressions/" + target), body);
}

TEST(FuzzReplay, TheCubeReadersSeedsAndFoundInputsRunClean) {
  replay_target("cube_reader", fuzz::cube_reader);
}
TEST(FuzzReplay, TheSceneJsonSeedsAndFoundInputsRunClean) {
  replay_target("scene_json", fuzz::scene_json);
}
TEST(FuzzReplay, TheRequestSeedsAndFoundInputsRunClean) { replay_target("request", fuzz::request); }
TEST(FuzzReplay, TheGatewaySeedsAndFoundInputsRunClean) { replay_target("gateway", fuzz::gateway); }
TEST(FuzzReplay, TheWavefunctionSeedsAndFoundInputsRunClean) {
  replay_target("wavefunction", fuzz::wavefunction);
}

}  // namespace
}  // namespace hvc
