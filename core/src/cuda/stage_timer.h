// Device time per wavefront stage, measured with CUDA events.
#pragma once
#include <cuda_runtime.h>

#include <vector>

#include "../backend.h"
#include "cuda_check.h"

namespace cudapt {

// Times device stages with pairs of events from a pool, summed once per batch after its final
// synchronisation, so timing adds no stall to the bounce loop.
class StageTimer {
 public:
  ~StageTimer() {
    for (cudaEvent_t e : pool_) cudaEventDestroy(e);
  }
  void begin(Stage s) {
    used_.push_back({s, next(), nullptr});
    CUDAPT_CUDA(cudaEventRecord(used_.back().start));
  }
  void end() {
    used_.back().end = next();
    CUDAPT_CUDA(cudaEventRecord(used_.back().end));
  }
  // The stream must have passed every recorded event (call after a synchronisation).
  void collect(BackendCounters& counters) {
    for (const Record& r : used_) {
      float ms = 0.0f;
      CUDAPT_CUDA(cudaEventElapsedTime(&ms, r.start, r.end));
      counters.stage_ns[r.stage] += uint64_t(double(ms) * 1e6);
    }
    used_.clear();
    cursor_ = 0;
  }

 private:
  struct Record {
    Stage stage;
    cudaEvent_t start, end;
  };
  cudaEvent_t next() {
    if (cursor_ == pool_.size()) {
      cudaEvent_t e;
      CUDAPT_CUDA(cudaEventCreate(&e));
      pool_.push_back(e);
    }
    return pool_[cursor_++];
  }
  std::vector<cudaEvent_t> pool_;
  size_t cursor_ = 0;
  std::vector<Record> used_;
};

}  // namespace cudapt
