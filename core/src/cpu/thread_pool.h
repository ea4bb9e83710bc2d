// A fixed set of worker threads running parallel-for jobs: tasks 0..n-1 are handed out one at a time,
// so fast and slow tiles balance themselves.
#pragma once
#include <condition_variable>
#include <cstddef>
#include <functional>
#include <mutex>
#include <string>
#include <system_error>
#include <thread>
#include <vector>

namespace cudapt {

class ThreadPool {
 public:
  explicit ThreadPool(unsigned threads);
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  // Runs task(i) for i in [0, n) on the workers and returns when all are done. The first exception a
  // task throws is rethrown here after the others finish.
  void parallel_for(size_t n, const std::function<void(size_t)>& task);
  unsigned size() const { return unsigned(workers_.size()); }
  // Empty, or what kept some of the asked-for threads from starting.
  const std::string& shortfall() const { return shortfall_; }

 private:
  void work(size_t index);
  static constexpr size_t kHeadroom = 4;  // threads given back when the system starts no more

  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable wake_, done_;
  const std::function<void(size_t)>* task_ = nullptr;
  size_t next_ = 0, count_ = 0, active_ = 0;
  size_t limit_ = ~size_t(0);  // workers from this index on leave (after a shortfall)
  uint64_t generation_ = 0;
  bool stop_ = false;
  std::exception_ptr error_;
  std::string shortfall_;
};

}  // namespace cudapt
