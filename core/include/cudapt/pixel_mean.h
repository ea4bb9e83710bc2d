// What a pixel shows: the sum of its samples over their count (black where it has none) times the film's
// exposure (Cycles applies Film > Exposure the same way, when a pass is read), as float32 RGBA; alpha 1, or a transparent film's mean alpha from the pixel's pass sums (null otherwise). The host
// film and a device's display image both compute it here, so a streamed pass and the final image read
// from the film are the same bit for bit.
#pragma once
#include "config.h"
#include "passes.h"

namespace cudapt {

// Whether a pixel's sample, the count-th it keeps (its sample index while none is dropped), goes into the
// film's half buffer as well: Cycles' class A (Christensen et al.'s split of progressive multi-jittered
// sequences, the parity of the index's odd bits), so that with Sobol points each half is itself well
// stratified and the halves' difference still measures the error; any split suits independent samples.
CUDAPT_HD inline bool in_half_buffer(uint32_t count) {
  uint32_t x = count & 0xaaaaaaaau;
  x ^= x >> 16;
  x ^= x >> 8;
  x ^= x >> 4;
  x ^= x >> 2;
  x ^= x >> 1;
  return (x & 1u) != 0;
}

// pass_sums: the pixel's kPassFloats pass sums on a transparent film, else null.
CUDAPT_HD inline void pixel_mean(const double* sum3, uint32_t count, const double* pass_sums, float exposure,
                                 float* rgba) {
  double inv = count ? 1.0 / count : 0.0;
  double scale = inv * exposure;
  rgba[0] = float(sum3[0] * scale);
  rgba[1] = float(sum3[1] * scale);
  rgba[2] = float(sum3[2] * scale);
  rgba[3] = pass_sums ? float(pass_sums[kPassAlpha] * inv) : 1.0f;
}

}  // namespace cudapt
