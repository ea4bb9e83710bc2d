#include "thread_pool.h"

#include <algorithm>

namespace cudapt {

ThreadPool::ThreadPool(unsigned threads) {
  if (threads == 0) threads = 1;
  try {
    for (unsigned i = 0; i < threads; ++i) workers_.emplace_back([this, i] { work(i); });
  } catch (const std::system_error& e) {
    // The system would start no more (a process or memory limit): work with fewer, leaving room for
    // the threads of the renderer and its caller, and say so. With none there is nothing to render with.
    if (workers_.empty()) throw;
    size_t keep = std::max<size_t>(1, workers_.size() > kHeadroom ? workers_.size() - kHeadroom : 1);
    {
      std::lock_guard<std::mutex> lock(mutex_);
      limit_ = keep;
    }
    wake_.notify_all();
    for (size_t i = keep; i < workers_.size(); ++i) workers_[i].join();
    workers_.resize(keep);
    shortfall_ = "running " + std::to_string(keep) + " of the " + std::to_string(threads) +
                 " CPU threads asked for (" + e.what() + ")";
  }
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

void ThreadPool::work(size_t index) {
  uint64_t seen = 0;
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    wake_.wait(lock, [&] { return stop_ || index >= limit_ || (task_ && generation_ != seen && next_ < count_); });
    if (stop_ || index >= limit_) return;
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
