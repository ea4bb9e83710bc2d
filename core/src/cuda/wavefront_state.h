// The CUDA backend's wavefront state, owned: the buffers behind a Wavefront (wavefront_kernels.cuh), the
// material queues, CUB's scratch for the partitions, path refill's record of jobs, and the per-bounce
// counts the host reads back a bounce late. Grown to a batch's size and kept for the next batches.
#pragma once
#include <algorithm>
#include <array>
#include <vector>

#include "device_buffer.h"
#include "path_partition.cuh"
#include "soa_buffer.h"
#include "wavefront_kernels.cuh"

namespace cudapt {

class WavefrontState {
 public:
  WavefrontState() = default;
  WavefrontState(const WavefrontState&) = delete;
  WavefrontState& operator=(const WavefrontState&) = delete;
  ~WavefrontState() {
    for (cudaEvent_t e : bounce_done_) cudaEventDestroy(e);
  }

  // Room for a batch of `slots` paths, recording render passes or not; with path refill, for its `jobs`
  // samples too. What view() hands the kernels follows this batch's choices.
  void reserve(uint32_t slots, bool passes, bool refill, uint32_t jobs) {
    if (paths_.size() < slots) {
      paths_.allocate(slots);
      hits_.allocate(slots);
      shadows_.allocate(slots);
      indices_.allocate(slots);
      spare_indices_.allocate(slots);
      alive_.allocate(slots);
      found_.allocate(slots);
      keys_.allocate(slots);
      wide_keys_.allocate(slots);
      queues_.allocate(2 * size_t(slots));
      live_.allocate(1);
      queue_counts_.allocate(2);
      size_t bytes = 0, slot_bytes = 0, queue_bytes = 0;
      partition_alive(nullptr, bytes, indices_.data(), spare_indices_.data(), live_.data(), slots, nullptr);
      partition_alive(nullptr, slot_bytes, all_slots(), spare_indices_.data(), live_.data(), slots, nullptr);
      partition_queues(nullptr, queue_bytes, indices_.data(), queues_.data(), queues_.data() + slots,
                       queue_counts_.data(), slots, nullptr, nullptr);
      partition_temp_.allocate(std::max({bytes, slot_bytes, queue_bytes}));
    }
    passes_on_ = passes;
    refill_on_ = refill;
    if (passes && passes_.size() < slots) passes_.allocate(slots);
    if (refill) {
      if (slot_job_.size() < slots) slot_job_.allocate(slots);
      if (results_.size() < jobs) results_.allocate(jobs);
      if (passes && job_passes_.size() < jobs) job_passes_.allocate(jobs);
      if (!next_job_.size()) next_job_.allocate(1);
    }
  }

  // Counters for `bounces` bounces, zeroed.
  void reserve_bounces(uint32_t bounces) {
    if (traced_.size() < bounces) {
      traced_.allocate(bounces);
      traced_host_.allocate(bounces);
      next_job_host_.allocate(bounces);
      while (bounce_done_.size() < bounces) {
        cudaEvent_t e;
        CUDAPT_CUDA(cudaEventCreateWithFlags(&e, cudaEventDisableTiming));
        bounce_done_.push_back(e);
      }
    }
    traced_.zero();
  }

  // Compaction swaps the index lists: take a fresh view for each launch.
  Wavefront view() const {
    PathPasses* passes = passes_on_ ? passes_.data() : nullptr;
    RefillState refill{nullptr, nullptr, nullptr, nullptr};
    if (refill_on_) refill = {slot_job_.data(), next_job_.data(), results_.data(), passes ? job_passes_.data() : nullptr};
    return Wavefront{paths_.span(), hits_.span(), shadows_.span(), indices_.data(), live_.data(), alive_.data(),
                     found_.data(), keys_.data(),  passes,          refill};
  }
  Queue live_paths() const { return Queue{live_.data(), indices_.data()}; }
  unsigned long long* traced(uint32_t bounce) const { return traced_.data() + bounce; }
  unsigned long long* wide_keys() const { return wide_keys_.data(); }

  // The live paths to the front of the index list (their count into live), over positions [0, bound),
  // in their previous order or, with every slot in use (path refill), in slot order.
  void compact(uint32_t bound, bool slot_order) {
    size_t bytes = partition_temp_.size();
    if (slot_order)
      partition_alive(partition_temp_.data(), bytes, all_slots(), spare_indices_.data(), live_.data(), bound,
                      alive_.data());
    else
      partition_alive(partition_temp_.data(), bytes, indices_.data(), spare_indices_.data(), live_.data(), bound,
                      alive_.data());
    CUDAPT_CUDA_LAUNCH("cub::DevicePartition::If");
    std::swap(indices_, spare_indices_);
  }

  // The live paths among positions [0, bound) into the diffuse queue and the specular one.
  std::array<Queue, 2> split_queues(uint32_t bound) {
    size_t bytes = partition_temp_.size();
    uint32_t* diffuse = queues_.data();
    uint32_t* specular = queues_.data() + paths_.size();
    partition_queues(partition_temp_.data(), bytes, indices_.data(), diffuse, specular, queue_counts_.data(), bound,
                     alive_.data(), found_.data());
    CUDAPT_CUDA_LAUNCH("cub::DevicePartition::If (queues)");
    return {Queue{queue_counts_.data(), diffuse}, Queue{queue_counts_.data() + 1, specular}};
  }

  // After a bounce's launches: its traced count (and with refill the next job) on their way to the host.
  void end_bounce(uint32_t bounce, bool refilled) {
    if (refilled)
      CUDAPT_CUDA(cudaMemcpyAsync(next_job_host_.data() + bounce, next_job_.data(), sizeof(uint32_t),
                                  cudaMemcpyDeviceToHost));
    CUDAPT_CUDA(cudaMemcpyAsync(traced_host_.data() + bounce, traced_.data() + bounce, sizeof(unsigned long long),
                                cudaMemcpyDeviceToHost));
    CUDAPT_CUDA(cudaEventRecord(bounce_done_[bounce]));
  }
  // Waits for bounce's counts (end_bounce).
  void wait_bounce(uint32_t bounce) const { CUDAPT_CUDA(cudaEventSynchronize(bounce_done_[bounce])); }
  uint64_t traced_host(uint32_t bounce) const { return traced_host_.data()[bounce]; }
  uint32_t next_job_host(uint32_t bounce) const { return next_job_host_.data()[bounce]; }

 private:
  bool passes_on_ = false, refill_on_ = false;
  SoaBuffer<PathState> paths_;
  SoaBuffer<Hit> hits_;
  SoaBuffer<ShadowRay> shadows_;
  DeviceBuffer<uint32_t> indices_, spare_indices_, alive_, found_, keys_;
  DeviceBuffer<unsigned long long> wide_keys_;  // a windowed sort's keys
  DeviceBuffer<uint32_t> live_;          // live slots at the front of indices_ (the rest are finished)
  DeviceBuffer<uint32_t> queues_;        // with material queues: the diffuse queue, then the specular one
  DeviceBuffer<uint32_t> queue_counts_;  // their lengths
  DeviceBuffer<char> partition_temp_;    // CUB's scratch for the partitions, sized once per batch size
  DeviceBuffer<PathPasses> passes_;
  // Path refill: each slot's job, the next job to start, and the finished jobs' samples.
  DeviceBuffer<uint32_t> slot_job_, next_job_;
  DeviceBuffer<vec3> results_;
  DeviceBuffer<PathPasses> job_passes_;
  DeviceBuffer<unsigned long long> traced_;  // segments traced per bounce of the current batch
  PinnedBuffer<unsigned long long> traced_host_;
  PinnedBuffer<uint32_t> next_job_host_;
  std::vector<cudaEvent_t> bounce_done_;
};

}  // namespace cudapt
