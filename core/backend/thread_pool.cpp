#include "core/backend/thread_pool.h"

#include <algorithm>

namespace hvc {

ThreadPool::ThreadPool(unsigned threads) {
  if (threads == 0) threads = std::max(1u, std::thread::hardware_concurrency());
  for (unsigned i = 1; i < threads; ++i) workers_.emplace_back([this] { work(); });
}

ThreadPool::~ThreadPool() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  work_ready_.notify_all();
  for (std::thread& t : workers_) t.join();
}

ThreadPool::Loop* ThreadPool::pick(WorkPriority floor) {
  Loop* best = nullptr;
  for (Loop& l : loops_) {
    if (l.next >= l.n || l.priority < floor) continue;
    if (best == nullptr || l.priority > best->priority) best = &l;
  }
  return best;
}

void ThreadPool::run_grain(Loop& loop, std::unique_lock<std::mutex>& lock) {
  const long long begin = loop.next, end = std::min(loop.n, begin + loop.grain);
  loop.next = end;
  lock.unlock();
  (*loop.body)(begin, end);
  lock.lock();
  loop.pending -= end - begin;
  if (loop.pending == 0) loop_done_.notify_all();
}

void ThreadPool::work() {
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    Loop* loop = nullptr;
    work_ready_.wait(lock, [&] { return stop_ || (loop = pick(WorkPriority::kBatch)) != nullptr; });
    if (stop_) return;
    run_grain(*loop, lock);
  }
}

void ThreadPool::parallel_for(long long n, const std::function<void(long long, long long)>& body,
                              LoopOptions options) {
  if (n <= 0) return;
  if (workers_.empty() || n == 1) {
    body(0, n);
    return;
  }
  const long long grain =
      options.grain > 0 ? options.grain : std::max(1LL, n / (8LL * static_cast<long long>(size())));
  std::unique_lock<std::mutex> lock(mutex_);
  loops_.push_back({&body, n, grain, options.priority, 0, n});
  Loop& mine = loops_.back();
  const auto it = std::prev(loops_.end());
  work_ready_.notify_all();
  while (mine.pending > 0) {
    // A loop that outranks this one first, then its own grains, then any of equal rank; else
    // wait for the grains others are running.
    Loop* loop = pick(options.priority);
    if (mine.next < mine.n && (loop == nullptr || loop->priority <= mine.priority)) loop = &mine;
    if (loop != nullptr) {
      run_grain(*loop, lock);
    } else {
      loop_done_.wait(lock);
    }
  }
  loops_.erase(it);
}

}  // namespace hvc
