#include "core/util/tool_main.h"

#include <cstdio>
#include <string>

namespace hvc {

int tool_main(std::string_view name, std::string_view usage, int argc, char** argv,
              const std::function<Status()>& parse, const std::function<int()>& run) {
  for (int i = 1; i < argc; ++i) {
    const std::string_view arg(argv[i]);
    if (arg == "--help" || arg == "-h") {
      std::fwrite(usage.data(), 1, usage.size(), stdout);
      return 0;
    }
  }
  if (const Status s = parse(); !s.ok()) {
    std::fprintf(stderr, "%.*s: %s\n%.*s", static_cast<int>(name.size()), name.data(),
                 s.message().c_str(), static_cast<int>(usage.size()), usage.data());
    return 2;
  }
  return run();
}

int tool_failure(std::string_view name, const Status& status) {
  std::fprintf(stderr, "%.*s: %s\n", static_cast<int>(name.size()), name.data(),
               status.to_string().c_str());
  return 1;
}

}  // namespace hvc
