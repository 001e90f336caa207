#include "core/backend/thread_pool.h"

namespace hvc {

ThreadPool::ThreadPool(unsigned threads) {
  if (threads == 0) threads = std::max(1u, std::thread::hardware_concurrency());
  for (unsigned i = 1; i < threads; ++i) workers_.emplace_back([this, i] { work(i); });
}

ThreadPool::~ThreadPool() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  for (std::thread& t : workers_) t.join();
}

namespace {
void run_chunk(const std::function<void(long long, long long)>& body, long long n, unsigned index,
               unsigned parts) {
  const long long begin = n * index / parts, end = n * (index + 1) / parts;
  if (begin < end) body(begin, end);
}
}  // namespace

void ThreadPool::work(unsigned index) {
  unsigned seen = 0;
  for (;;) {
    std::unique_lock<std::mutex> lock(mutex_);
    wake_.wait(lock, [&] { return stop_ || generation_ != seen; });
    if (stop_) return;
    seen = generation_;
    const auto* body = body_;
    const long long n = n_;
    lock.unlock();
    run_chunk(*body, n, index, size());
    lock.lock();
    if (--pending_ == 0) done_.notify_one();
  }
}

void ThreadPool::parallel_for(long long n, const std::function<void(long long, long long)>& body) {
  if (n <= 0) return;
  std::lock_guard<std::mutex> call(call_mutex_);
  if (workers_.empty() || n == 1) {
    body(0, n);
    return;
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    body_ = &body;
    n_ = n;
    pending_ = static_cast<unsigned>(workers_.size());
    ++generation_;
  }
  wake_.notify_all();
  run_chunk(body, n, 0, size());
  std::unique_lock<std::mutex> lock(mutex_);
  done_.wait(lock, [&] { return pending_ == 0; });
}

}  // namespace hvc
