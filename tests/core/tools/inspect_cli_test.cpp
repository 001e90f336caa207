// Runs the real hvcast-inspect binary, as a user would.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/data/builtin.h"
#include "test_support.h"
#include "tool_runner.h"

namespace hvc {
namespace {

using hvc::testing::TempDir;
using hvc::testing::ToolRun;

ToolRun run_inspect(const std::string& args) {
  return hvc::testing::run_tool("hvcast-inspect", args);
}

TEST(InspectCli, PrintsOneJsonObjectPerFileWithTheDocumentedKeys) {
  const std::string a = builtin_data_dir() + "/hcn-hnc/frame00-hcn.density.cube.gz";
  const std::string b = hvc::testing::test_data("cube/nwchem-water-density.cube");
  const ToolRun r = run_inspect("--json " + a + " " + b);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::istringstream lines(r.out);
  std::string first, second, extra;
  ASSERT_TRUE(std::getline(lines, first));
  ASSERT_TRUE(std::getline(lines, second));
  EXPECT_FALSE(std::getline(lines, extra));
  for (const char* key :
       {"\"dims\":[57,49,45]", "\"origin_bohr\":[-7,-6,-5.5]", "\"axes_bohr\":[[0.25,0,0],",
        "\"units\":\"bohr\"", "\"atoms\":[{\"z\":1,\"element\":\"H\",\"pos_bohr\":[",
        "\"fields\":[{\"min\":"}) {
    EXPECT_NE(first.find(key), std::string::npos) << key << " in " << first.substr(0, 300);
  }
  EXPECT_NE(second.find("\"element\":\"O\""), std::string::npos);
  EXPECT_NE(second.find("\"dims\":[21,25,19]"), std::string::npos);
}

TEST(InspectCli, PrintsAReadableSummary) {
  const ToolRun r = run_inspect(builtin_data_dir() + "/hcn-hnc/frame06-ts.esp.cube.gz");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("dims: 57 x 49 x 45"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("units in file: bohr"), std::string::npos);
  EXPECT_NE(r.out.find("C-N"), std::string::npos);
}

TEST(InspectCli, ExitsNonZeroWithTheErrorOnStderrForABadFile) {
  TempDir dir;
  const std::string bad =
      dir.write("bad.cube", "t\nt\n 1 0 0 0\n 2 1 0 0\n 2 0 1 0\n 2 0 0 1\n 1 0 0 0 0\n 1.0 2.0\n");
  const std::string good = hvc::testing::test_data("cube/nwchem-water-density.cube");
  const ToolRun r = run_inspect(bad + " " + good);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("bad.cube:8: data truncated: expected 8 values, found 2"), std::string::npos)
      << r.err;
  EXPECT_NE(r.out.find("nwchem-water-density.cube"),
            std::string::npos);  // the good file still printed
}

TEST(InspectCli, RejectsUnknownOptionsAndMissingFiles) {
  EXPECT_EQ(run_inspect("--colour").exit_code, 2);
  EXPECT_EQ(run_inspect("").exit_code, 2);
  const ToolRun r = run_inspect("/no/such.cube");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("/no/such.cube"), std::string::npos);
}

}  // namespace
}  // namespace hvc
