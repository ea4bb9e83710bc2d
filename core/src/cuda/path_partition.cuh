// CUB partitions of the path slots: the live ones to the front (stream compaction), and the live ones
// into the two material queues.
#pragma once
#include <cub/device/device_partition.cuh>
#include <thrust/iterator/counting_iterator.h>
#include <thrust/iterator/discard_iterator.h>

#include "cuda_check.h"
#include "wavefront_kernels.cuh"

namespace cudapt {

struct IsAlive {
  const uint32_t* alive;
  __device__ bool operator()(uint32_t i) const { return alive[i] != 0; }
};

// A live path whose segment found (or did not find) a surface needing the specular code.
struct InQueue {
  const uint32_t* alive;
  const uint32_t* found;
  bool specular;
  __device__ bool operator()(uint32_t i) const { return alive[i] && (found[i] == kFoundSpecularSurface) == specular; }
};

// The live paths among indices[0, count) into two queues by found[] (queue_counts[0] and [1] of them);
// the finished ones are dropped. Called with temp null it sets temp_bytes, as CUB does.
void partition_queues(void* temp, size_t& temp_bytes, const uint32_t* indices, uint32_t* diffuse_queue,
                      uint32_t* specular_queue, uint32_t* queue_counts, uint32_t count, const uint32_t* alive,
                      const uint32_t* found) {
  CUDAPT_CUDA(cub::DevicePartition::If(temp, temp_bytes, indices, diffuse_queue, specular_queue,
                                       thrust::make_discard_iterator(), queue_counts, count,
                                       InQueue{alive, found, false}, InQueue{alive, found, true}));
}

// The slots of in whose paths go on, first and in their order, into out (the finished ones after them),
// their number into *live. With temp null, only sets temp_bytes to the scratch CUB needs.
template <class Slots>
void partition_alive(void* temp, size_t& temp_bytes, Slots in, uint32_t* out, uint32_t* live, uint32_t count,
                     const uint32_t* alive) {
  CUDAPT_CUDA(cub::DevicePartition::If(temp, temp_bytes, in, out, live, count, IsAlive{alive}));
}

// Slots 0, 1, ..., count - 1: with path refill the live paths are partitioned in slot order, since a
// partition of the previous order would, refill after refill, scatter a warp's 32 paths over the
// whole state array (uncoalesced loads).
inline thrust::counting_iterator<uint32_t> all_slots() { return thrust::counting_iterator<uint32_t>(0); }

}  // namespace cudapt
