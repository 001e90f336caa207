// Runs the real hvcast-sonify binary: Ogg Opus that opusinfo/opusdec accept and that libopus
// decodes to the requested length; WAV; bad arguments exit non-zero naming the problem.
#include <gtest/gtest.h>

#include <cstdlib>

#include "core/audio/opus_codec.h"
#include "core/image/image_io.h"
#include "test_support.h"
#include "tool_runner.h"

namespace hvc {
namespace {

using testing::run_tool;

bool have(const char* program) {
  return std::system((std::string("command -v ") + program + " >/dev/null 2>&1").c_str()) == 0;
}

TEST(SonifyCli, WritesOggOpusThatDecodesToTheRequestedLengthAndPrintsLengthAndPitch) {
  testing::TempDir dir;
  const auto r = run_tool("hvcast-sonify", "--probe nc-bond --duration 1.5 --from 0 --to 1 --out " +
                                               dir.file("a.opus"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("length 2.18"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("Hz"), std::string::npos);
  auto bytes = read_binary_file(dir.file("a.opus"));
  ASSERT_TRUE(bytes.ok());
  auto pcm = decode_ogg_opus(*bytes);
  ASSERT_TRUE(pcm.ok()) << pcm.status().to_string();
  EXPECT_EQ(pcm->size(), 72000u);
  if (!have("opusinfo") || !have("opusdec")) {
    GTEST_SKIP() << "opus-tools not installed (scripts/setup-debian.sh installs them)";
  }
  EXPECT_EQ(std::system(("opusinfo " + dir.file("a.opus") + " >/dev/null 2>&1").c_str()), 0);
  ASSERT_EQ(std::system(("opusdec --quiet " + dir.file("a.opus") + " " + dir.file("a.wav") +
                         " >/dev/null 2>&1")
                            .c_str()),
            0);
  auto wav = read_binary_file(dir.file("a.wav"));
  ASSERT_TRUE(wav.ok());
  // opusdec honours the pre-skip and the end trimming: 1.5 s of 16-bit mono after the header.
  EXPECT_NEAR(double(wav->size() - 44) / 2.0, 72000.0, 1.0);
}

TEST(SonifyCli, WritesWavAtTheRequestedRate) {
  testing::TempDir dir;
  const auto r = run_tool(
      "hvcast-sonify", "--probe bond:N-C --duration 0.5 --rate 96000 --out " + dir.file("b.wav"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto wav = read_binary_file(dir.file("b.wav"));
  ASSERT_TRUE(wav.ok());
  EXPECT_EQ(wav->size(), 44u + 2u * 48000u);
}

TEST(SonifyCli, BadArgumentsExitNonZeroNamingTheProblem) {
  testing::TempDir dir;
  const std::string out = " --out " + dir.file("x.opus");
  const struct {
    std::string args, expect;
  } cases[] = {
      {"--duration 1" + out, "--probe"},
      {"--probe nc-bond" + out, "--duration"},
      {"--probe nc-bond --duration -2" + out, "--duration"},
      {"--probe nope --duration 1" + out, "nope"},
      {"--probe bond:N-N --duration 1" + out, "N-N"},
      {"--probe nc-bond --duration 1 --from 0 --to 3" + out, "3"},
      {"--probe nc-bond --duration 1 --out " + dir.file("x.mp3"), ".opus"},
      {"--probe nc-bond --duration 1 --rate 44100" + out, "48000"},
      {"--probe ray:0,0:1,0,0 --duration 1" + out, "x,y,z"},
  };
  for (const auto& c : cases) {
    const auto r = run_tool("hvcast-sonify", c.args);
    EXPECT_NE(r.exit_code, 0) << c.args;
    EXPECT_NE(r.err.find(c.expect), std::string::npos) << c.args << ": " << r.err;
  }
}

}  // namespace
}  // namespace hvc
