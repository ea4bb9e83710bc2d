// What a pixel shows: the sum of its samples over their count (black where it has none), as float32
// RGBA; alpha 1, or a transparent film's mean alpha from alpha_sum (null otherwise). The host film and a
// device's display image both compute it here, so a streamed pass and the final image read from the
// film are the same bit for bit.
#pragma once
#include "config.h"

namespace cudapt {

CUDAPT_HD inline void pixel_mean(const double* sum3, uint32_t count, const double* alpha_sum, float* rgba) {
  double inv = count ? 1.0 / count : 0.0;
  rgba[0] = float(sum3[0] * inv);
  rgba[1] = float(sum3[1] * inv);
  rgba[2] = float(sum3[2] * inv);
  rgba[3] = alpha_sum ? float(*alpha_sum * inv) : 1.0f;
}

}  // namespace cudapt
