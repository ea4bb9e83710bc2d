// The CUDA backend's factory; its kernels live in cuda_backend.cu (nvcc only).
#pragma once
#include <memory>

#include <cudapt/ray.h>

#include <vector>

#include "../backend.h"

namespace cudapt {

class Scene;

struct TraceTiming {
  double seconds;  // median time of one launch over all rays
  uint64_t hits;
};

// Throws DeviceError when the build has no CUDA backend or the device cannot be used.
std::unique_ptr<Backend> make_cuda_backend(int device);

// The traversal micro-benchmark: closest (or any) hits of rays given in render space, on device 0.
// t receives the hit distance per ray (infinity for a miss; 0 for an any-hit).
TraceTiming cuda_trace_rays(Scene& scene, const std::vector<Ray>& rays, bool any_hit, int repeats,
                            std::vector<float>& t);

}  // namespace cudapt
