// The shape of every hvcast program's main, so that they all behave alike on the command line:
// --help or -h prints the usage to stdout and exits 0; a command line that does not parse prints
// "NAME: what was wrong" and the usage to stderr and exits 2; otherwise the program runs and its
// result is the exit status (tool_failure: "NAME: error" on stderr, 1).
#pragma once

#include <functional>
#include <string_view>

#include "core/util/status.h"

namespace hvc {

int tool_main(std::string_view name, std::string_view usage, int argc, char** argv,
              const std::function<Status()>& parse, const std::function<int()>& run);

// Reports a failure of the run itself (not of the command line); returns 1.
int tool_failure(std::string_view name, const Status& status);

}  // namespace hvc
