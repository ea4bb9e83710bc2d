// What a pixel shows: the sum of its samples over their count (black where it has none) times the film's
// exposure (Cycles applies Film > Exposure the same way, when a pass is read), as float32 RGBA; alpha 1, or a transparent film's mean alpha from the pixel's pass sums (null otherwise). The host
// film and a device's display image both compute it here, so a streamed pass and the final image read
// from the film are the same bit for bit.
#pragma once
#include "config.h"
#include "passes.h"

namespace cudapt {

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
