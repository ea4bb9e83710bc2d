// Adaptive sampling on the device: adaptive.h's tests over the device's own film, and the pixels that
// still take samples selected in the pixel list's order (so a batch's paths stay in tile order).
#pragma once
#include <cudapt/adaptive.h>

#include <cub/device/device_select.cuh>

#include "cuda_check.h"

namespace cudapt {

// Re-checks every pixel not yet converged.
__global__ void convergence_kernel(uint32_t pixel_count, const double* sums, const uint32_t* counts,
                                   const float* half_sums, const uint32_t* half_counts, float exposure,
                                   float threshold, uint8_t* converged) {
  uint32_t p = blockIdx.x * blockDim.x + threadIdx.x;
  if (p >= pixel_count || converged[p]) return;
  converged[p] = pixel_converged(sums + 3 * size_t(p), counts[p], half_sums + 3 * size_t(p), half_counts[p], exposure,
                                 threshold);
}

// Per entry of the pixel list (every pixel once): whether it stops (it and its neighbours converged), into
// stopped (row-major: the next check's flags) and, negated, into sampling (per entry).
__global__ void dilate_kernel(uint32_t count, const uint2* pixels, const uint8_t* converged, uint32_t width,
                              uint32_t height, uint8_t* stopped, uint8_t* sampling) {
  uint32_t i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i >= count) return;
  uint2 px = pixels[i];
  bool stop = neighbourhood_converged(converged, width, height, px.x, px.y);
  stopped[size_t(px.y) * width + px.x] = stop;
  sampling[i] = !stop;
}

// The pixels whose sampling flag is set, in order, into out and their number into *selected. With temp
// null, only sets temp_bytes to the scratch CUB needs.
inline void select_sampling(void* temp, size_t& temp_bytes, const uint2* pixels, const uint8_t* sampling, uint2* out,
                            uint32_t* selected, uint32_t count) {
  CUDAPT_CUDA(cub::DeviceSelect::Flagged(temp, temp_bytes, pixels, sampling, out, selected, count));
}

}  // namespace cudapt
