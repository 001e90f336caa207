// A fixed pool of worker threads for data-parallel loops (the CPU backend's dispatcher).
#pragma once

#include <condition_variable>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace hvc {

class ThreadPool {
 public:
  // threads = 0: one per hardware thread.
  explicit ThreadPool(unsigned threads = 0);
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  unsigned size() const { return static_cast<unsigned>(workers_.size()) + 1; }
  // Runs body(begin, end) over [0, n) in contiguous chunks on the workers and the calling
  // thread; returns when all are done. Calls from several threads are serialised.
  void parallel_for(long long n, const std::function<void(long long, long long)>& body);

 private:
  void work(unsigned index);

  std::vector<std::thread> workers_;
  std::mutex call_mutex_;  // one parallel_for at a time
  std::mutex mutex_;
  std::condition_variable wake_, done_;
  const std::function<void(long long, long long)>* body_ = nullptr;
  long long n_ = 0;
  unsigned generation_ = 0;
  unsigned pending_ = 0;
  bool stop_ = false;
};

}  // namespace hvc
