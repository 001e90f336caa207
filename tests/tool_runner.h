// Runs the project's real command-line tools, as a user would, and captures what they print.
#pragma once

#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "test_support.h"

namespace hvc::testing {

struct ToolRun {
  int exit_code;
  std::string out, err;
};

// The tool built beside the tests (HVCAST_TOOLS_DIR); in a bundle (deploy/bundle.sh) it sits
// next to the test binary.
inline std::string tool_exe(const std::string& name) {
  const std::filesystem::path built = std::filesystem::path(HVCAST_TOOLS_DIR) / name;
  if (std::filesystem::exists(built)) return built.string();
#ifdef HVCAST_SERVER_TOOLS_DIR
  const std::filesystem::path server_tool = std::filesystem::path(HVCAST_SERVER_TOOLS_DIR) / name;
  if (std::filesystem::exists(server_tool)) return server_tool.string();
#endif
  return (executable_dir() / name).string();
}

inline ToolRun run_tool(const std::string& name, const std::string& args) {
  TempDir dir;
  const std::string cmd = tool_exe(name) + " " + args + " 2>" + dir.file("err");
  ToolRun r{};
  FILE* p = popen(cmd.c_str(), "r");
  char buf[4096];
  std::size_t n;
  while ((n = fread(buf, 1, sizeof buf, p)) > 0) r.out.append(buf, n);
  const int status = pclose(p);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream e(dir.file("err"));
  std::stringstream ss;
  ss << e.rdbuf();
  r.err = ss.str();
  return r;
}

}  // namespace hvc::testing
