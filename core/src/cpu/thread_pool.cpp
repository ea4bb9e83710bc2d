#include "thread_pool.h"

namespace cudapt {

ThreadPool::ThreadPool(unsigned threads) {
  if (threads == 0) threads = 1;
  for (unsigned i = 0; i < threads; ++i) workers_.emplace_back([this] { work(); });
}

ThreadPool::~ThreadPool() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  for (std::thread& t : workers_) t.join();
}

void ThreadPool::parallel_for(size_t n, const std::function<void(size_t)>& task) {
  std::unique_lock<std::mutex> lock(mutex_);
  task_ = &task;
  next_ = 0;
  count_ = n;
  error_ = nullptr;
  generation_++;
  wake_.notify_all();
  done_.wait(lock, [&] { return next_ >= count_ && active_ == 0; });
  task_ = nullptr;
  if (error_) std::rethrow_exception(error_);
}

void ThreadPool::work() {
  uint64_t seen = 0;
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    wake_.wait(lock, [&] { return stop_ || (task_ && generation_ != seen && next_ < count_); });
    if (stop_) return;
    while (task_ && next_ < count_) {
      size_t i = next_++;
      active_++;
      const std::function<void(size_t)>* task = task_;
      lock.unlock();
      try {
        (*task)(i);
      } catch (...) {
        lock.lock();
        if (!error_) error_ = std::current_exception();
        next_ = count_;  // skip the rest
        lock.unlock();
      }
      lock.lock();
      active_--;
    }
    seen = generation_;
    if (active_ == 0) done_.notify_all();
  }
}

}  // namespace cudapt
