// Runs the real hvcast-render binary: a good command writes a decodable image; bad arguments
// exit non-zero with a message naming what was wrong.
#include <gtest/gtest.h>

#include "core/image/image_io.h"
#include "test_support.h"
#include "tool_runner.h"

namespace hvc {
namespace {

using testing::run_tool;

TEST(RenderCli, WritesPngAndJpegImagesOfTheBuiltInScene) {
  testing::TempDir dir;
  const auto png =
      run_tool("hvcast-render", "--backend cpu --size 40x30 --time 0.3 --out " + dir.file("a.png"));
  ASSERT_EQ(png.exit_code, 0) << png.err;
  EXPECT_NE(png.out.find("40x30"), std::string::npos);
  auto img = read_png_file(dir.file("a.png"));
  ASSERT_TRUE(img.ok());
  EXPECT_EQ(img->width, 40);
  const auto jpg = run_tool("hvcast-render",
                            "--backend cpu --size 40x30 --quality draft "
                            "--orbit 30,10 --optical ea --out " +
                                dir.file("a.jpg"));
  ASSERT_EQ(jpg.exit_code, 0) << jpg.err;
  auto bytes = read_binary_file(dir.file("a.jpg"));
  ASSERT_TRUE(bytes.ok());
  auto decoded = decode_jpeg(bytes->data(), bytes->size());
  ASSERT_TRUE(decoded.ok());
  EXPECT_EQ(decoded->height, 30);
}

TEST(RenderCli, BadArgumentsExitNonZeroNamingTheProblem) {
  testing::TempDir dir;
  const std::string out = " --out " + dir.file("x.png");
  const struct {
    std::string args, expect;
  } cases[] = {
      {"--size 0x10" + out, "--size"},
      {"--size 640" + out, "WxH"},
      {"--time nope" + out, "--time"},
      {"--time 2" + out, "2"},
      {"--backend gpu" + out, "gpu"},
      {"--quality ultra" + out, "ultra"},
      {"--eye 1,2" + out, "--eye"},
      {"--fov 0" + out, "field of view"},
      {"--scene no-such-scene" + out, "no-such-scene"},
      {"--frobnicate 1" + out, "--frobnicate"},
      {"--size 8x8 --out " + dir.file("x.bmp"), ".png"},
      {"--size 8x8", "--out"},
  };
  for (const auto& c : cases) {
    const auto r = run_tool("hvcast-render", "--backend cpu " + c.args);
    EXPECT_NE(r.exit_code, 0) << c.args;
    EXPECT_NE(r.err.find(c.expect), std::string::npos) << c.args << ": " << r.err;
  }
}

}  // namespace
}  // namespace hvc
