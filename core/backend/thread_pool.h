// A fixed pool of worker threads for data-parallel loops (the CPU backend's dispatcher).
//
// Several callers may run loops at once (a server renders interactive frames while a batch frame
// is in progress). Work is claimed in small grains, highest priority first, so an interactive
// frame waits at most for the grain a thread is in, never for a whole batch frame: the fix for
// one client's 4K reference frame starving everyone else's views.
#pragma once

#include <condition_variable>
#include <functional>
#include <list>
#include <mutex>
#include <thread>
#include <vector>

#include "core/backend/work_priority.h"

namespace hvc {

struct LoopOptions {
  WorkPriority priority = WorkPriority::kInteractive;
  // Items claimed at once; 0: about eight grains per thread (contiguous ranges, as for voxels).
  long long grain = 0;
};

class ThreadPool {
 public:
  // threads = 0: one per hardware thread.
  explicit ThreadPool(unsigned threads = 0);
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  unsigned size() const { return static_cast<unsigned>(workers_.size()) + 1; }
  // Runs body(begin, end) over [0, n) in grains on the workers and the calling thread; returns
  // when all are done. While it waits, the calling thread helps loops of its own priority or
  // higher (never lower: an interactive caller never finishes a batch grain before returning).
  void parallel_for(long long n, const std::function<void(long long, long long)>& body,
                    LoopOptions options = {});

 private:
  struct Loop {
    const std::function<void(long long, long long)>* body;
    long long n, grain;
    WorkPriority priority;
    long long next = 0;     // first item not yet claimed
    long long pending = 0;  // items claimed or not, not yet finished
  };
  // The loop a thread should take a grain from: the highest priority with items unclaimed (the
  // oldest among equals), of at least `floor`; null when none.
  Loop* pick(WorkPriority floor);
  // Claims and runs one grain of `loop`; `lock` is held on entry and on return.
  void run_grain(Loop& loop, std::unique_lock<std::mutex>& lock);
  void work();

  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable work_ready_, loop_done_;
  std::list<Loop> loops_;  // guarded by mutex_; stable addresses while callers wait
  bool stop_ = false;
};

}  // namespace hvc
