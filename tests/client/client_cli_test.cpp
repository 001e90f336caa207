// Runs the real hvcast-client binary against a real server on a loopback port: every subcommand
// a user has, and what it leaves on disk.
#include <gtest/gtest.h>

#include <filesystem>
#include <regex>

#include "core/audio/opus_codec.h"
#include "core/image/image_io.h"
#include "server/server_support.h"
#include "tool_runner.h"

namespace hvc {
namespace {

using testing::run_tool;

TEST(ClientCli, ListsDescribesAndFetchesAFrame) {
  testing::TestServer server;
  testing::TempDir dir;
  const std::string at = "--server " + server.address() + " ";
  auto list = run_tool("hvcast-client", at + "list");
  ASSERT_EQ(list.exit_code, 0) << list.err;
  EXPECT_NE(list.out.find("hcn-hnc"), std::string::npos);
  auto describe = run_tool("hvcast-client", at + "describe hcn-hnc");
  ASSERT_EQ(describe.exit_code, 0) << describe.err;
  EXPECT_NE(describe.out.find("probe nc-bond"), std::string::npos);
  auto frame = run_tool("hvcast-client",
                        at + "frame --size 48x36 --quality draft --out " + dir.file("f.jpg"));
  ASSERT_EQ(frame.exit_code, 0) << frame.err;
  auto bytes = read_binary_file(dir.file("f.jpg"));
  ASSERT_TRUE(bytes.ok());
  auto img = decode_jpeg(bytes->data(), bytes->size());
  ASSERT_TRUE(img.ok());
  EXPECT_EQ(img->width, 48);
}

TEST(ClientCli, SweepSavesNumberedFramesAndAnOggOpusFile) {
  testing::TestServer server;
  testing::TempDir dir;
  auto r = run_tool("hvcast-client", "--server " + server.address() +
                                         " sweep --frames 4 --size 32x24 --quality draft"
                                         " --audio-probe nc-bond --audio-seconds 0.5 --out " +
                                         dir.file("s"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (int i = 1; i <= 4; ++i) {
    EXPECT_TRUE(std::filesystem::exists(dir.file("s/frame-000" + std::to_string(i) + ".jpg")));
  }
  auto audio = read_binary_file(dir.file("s/audio.opus"));
  ASSERT_TRUE(audio.ok());
  auto pcm = decode_ogg_opus(*audio);
  ASSERT_TRUE(pcm.ok()) << pcm.status().to_string();
  EXPECT_EQ(pcm->size(), 24000u);
}

TEST(ClientCli, InteractReportsFpsAndLatency) {
  testing::TestServer server;
  auto r = run_tool("hvcast-client", "--server " + server.address() +
                                         " interact --size 32x24 --quality draft --seconds 1"
                                         " --update-rate 30 --audio");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(std::regex_search(r.out, std::regex(R"(\d+ frames in [0-9.]+ s: [0-9.]+ fps)")))
      << r.out;
  EXPECT_NE(r.out.find("p99"), std::string::npos) << r.out;
}

TEST(ClientCli, CreateThenJoinAsViewerSavesWhatArrives) {
  testing::TestServer server;
  testing::TempDir dir;
  const std::string at = "--server " + server.address() + " ";
  auto created = run_tool("hvcast-client", at + "create --size 32x24");
  ASSERT_EQ(created.exit_code, 0) << created.err;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(
      created.out, m, std::regex(R"(session (\w+)\npresenter token (\w+)\nviewer token (\w+))")))
      << created.out;
  auto joined = run_tool("hvcast-client", at + "join --session " + m[1].str() + " --token " +
                                              m[3].str() + " --seconds 1 --out " + dir.file("j"));
  ASSERT_EQ(joined.exit_code, 0) << joined.err;
  EXPECT_TRUE(std::filesystem::exists(dir.file("j/frame-00001.jpg")));
  auto wrong =
      run_tool("hvcast-client", at + "join --session " + m[1].str() + " --token nope --seconds 1");
  EXPECT_NE(wrong.exit_code, 0);
  EXPECT_NE(wrong.err.find("token"), std::string::npos) << wrong.err;
}

TEST(ClientCli, ReportsAnUnreachableServerAndBadArguments) {
  auto r = run_tool("hvcast-client", "--server 127.0.0.1:1 list");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("unavailable"), std::string::npos) << r.err;
  r = run_tool("hvcast-client", "frame --size 0x0 --out x.jpg");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--size"), std::string::npos);
  r = run_tool("hvcast-client", "frobnicate");
  EXPECT_EQ(r.exit_code, 2);
  // A mistyped flag is refused, not ignored (the frame would come out at the default size).
  r = run_tool("hvcast-client", "frame --sise 320x240 --out x.jpg");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("'frame' takes no --sise"), std::string::npos) << r.err;
  r = run_tool("hvcast-client", "sweep --frames many --out d");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--frames"), std::string::npos) << r.err;
}

TEST(ClientCli, LoadUploadsFilesMakesASceneAndFrameRendersIt) {
  testing::TestServer server;
  testing::TempDir dir;
  const std::string at = "--server " + server.address() + " ";
  const std::string data = testing::test_data("uploads/psi4-water/");
  std::string files;
  for (const char* name : {"a-far", "b-late", "c-early", "w-start"}) {
    files += " " + data + name + ".density.cube.gz " + data + name + ".esp.cube.gz";
  }
  auto load = run_tool("hvcast-client", at + "load water" + files + " " + data +
                                            "path.xyz --save-json " + dir.file("water.json"));
  ASSERT_EQ(load.exit_code, 0) << load.err;
  EXPECT_NE(load.out.find("uploaded 9 files"), std::string::npos) << load.out;
  EXPECT_NE(load.out.find("scene water"), std::string::npos) << load.out;
  EXPECT_NE(load.out.find("guesses:"), std::string::npos) << load.out;
  EXPECT_NE(load.out.find("path.xyz"), std::string::npos) << load.out;
  EXPECT_TRUE(std::filesystem::exists(dir.file("water.json")));
  auto again = run_tool("hvcast-client", at + "load water --replace" + files);
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_NE(again.out.find("0.00 MiB sent"), std::string::npos) << "held already: " << again.out;
  auto frame = run_tool("hvcast-client", at +
                                             "frame --scene water --size 48x36 --quality draft "
                                             "--out " +
                                             dir.file("w.jpg"));
  ASSERT_EQ(frame.exit_code, 0) << frame.err;
  EXPECT_TRUE(std::filesystem::exists(dir.file("w.jpg")));
  auto bad = run_tool("hvcast-client", at + "load notes " + data + "../make_upload_data.py");
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_NE(bad.err.find("make_upload_data.py"), std::string::npos) << bad.err;
  auto missing = run_tool("hvcast-client", at + "load nothing /no/such/file.cube");
  EXPECT_NE(missing.err.find("/no/such/file.cube"), std::string::npos) << missing.err;
}

TEST(ClientCli, ASessionIdThatMetadataCannotCarryIsAnErrorNotAnAbort) {
  testing::TestServer server;
  const std::string at = "--server " + server.address() + " ";
  // gRPC aborts the process (exit 134) on such metadata; the client must refuse it first.
  // As a shell passes them: a tab, a non-ASCII letter (e acute in UTF-8), 300 bytes.
  for (const std::string& id : {std::string("\"$(printf 'a\\tb')\""),
                                std::string("\"$(printf '\\303\\251')\""), std::string(300, 'x')}) {
    auto r = run_tool("hvcast-client", at + "join --session " + id + " --token t --seconds 1");
    EXPECT_EQ(r.exit_code, 2) << id << ": " << r.err;
    EXPECT_NE(r.err.find("--session"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("metadata"), std::string::npos) << r.err;
  }
}

}  // namespace
}  // namespace hvc
