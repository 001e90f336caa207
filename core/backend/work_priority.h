// Which work goes first where interactive frames and batch work share a backend.
#pragma once

namespace hvc {

// Interactive loops and frames are served before batch ones whenever both have work left.
enum class WorkPriority { kBatch = 0, kInteractive = 1 };

}  // namespace hvc
