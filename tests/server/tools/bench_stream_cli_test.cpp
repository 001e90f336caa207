// Runs the real hvcast-bench-stream binary, as a user would: bad arguments get an error that
// names the flag and the value, and a short run on the CPU prints its figures.
#include <gtest/gtest.h>

#include <string>

#include "tool_runner.h"

namespace hvc {
namespace {

using hvc::testing::ToolRun;

ToolRun run_bench_stream(const std::string& args) {
  return hvc::testing::run_tool("hvcast-bench-stream", args);
}

TEST(BenchStreamCli, NamesTheFlagAndTheValueOfABadNumberOrList) {
  for (const auto& [args, want] :
       {std::pair<std::string, std::string>{
            "many --clients 5,x", "--clients: expected a whole number in 1..100000, got 'x'"},
        {"many --clients ,", "--clients: expected a whole number in 1..100000, got ''"},
        {"many --clients ''", "--clients needs a list such as 10,25,50"},
        {"viewers --viewers 0", "--viewers: expected a whole number in 1..100000, got '0'"},
        {"single --seconds soon", "--seconds: expected a finite number, got 'soon'"},
        {"many --render-workers 999",
         "--render-workers: expected a whole number in 1..256, got '999'"},
        {"many --texels quarter", "--texels must be float or half, not 'quarter'"},
        {"many --fps", "--fps"}}) {
    const ToolRun r = run_bench_stream(args);
    EXPECT_EQ(r.exit_code, 2) << args;
    EXPECT_NE(r.err.find(want), std::string::npos) << args << ": " << r.err;
  }
}

TEST(BenchStreamCli, RunsTwoSmallSessionsOnTheCpuAndSaysWhetherTheyWereSustained) {
  const ToolRun r =
      run_bench_stream("many --backend cpu --size 96x64 --clients 2 --seconds 1 --fps 10");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("2 sessions 96x64 at 10 fps asked"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("sessions sustained at 10 fps with p99 < 50 ms:"), std::string::npos)
      << r.out;
  // Kernel times are the GPU's: the CPU run prints none.
  EXPECT_EQ(r.out.find("render kernels"), std::string::npos) << r.out;
}

}  // namespace
}  // namespace hvc
