// Adaptive sampling as Cycles does it: a pixel stops taking samples once the difference between the mean
// of all its samples and the mean of half of them (the film's half buffer), relative to the square
// root of its brightness, is under the noise threshold. The check runs every kAdaptiveStep samples after
// a minimum, and a pixel next to one that still needs samples keeps sampling too (a 3x3 dilation: Cycles'
// two box-filter passes). The host film and the CUDA backend's kernels both call these.
#pragma once
#include <algorithm>
#include <cmath>

#include "config.h"
#include "settings.h"

namespace cudapt {

constexpr uint32_t kAdaptiveStep = 16;  // samples between checks, as Cycles

// The schedule a render's settings give (Cycles' Integrator::get_adaptive_sampling): threshold 0 picks
// max(0.001, 1 / samples), min samples 0 picks max(4, 16 / threshold^0.3); the threshold the pixels are
// held to is 5x the user's (Cycles' scale, so that its numbers mean what they mean there).
struct AdaptiveSchedule {
  bool use = false;
  float threshold = 0.0f;
  uint32_t min_samples = 0;

  // The sample count after which the next check runs, for a render that has done `done` samples: the
  // first check comes after ((min_samples + 1) | (step - 1)) + 1 samples, then every step.
  uint32_t next_check(uint32_t done) const {
    uint32_t first = ((min_samples + 1) | (kAdaptiveStep - 1)) + 1;
    if (done < first) return first;
    return (done / kAdaptiveStep + 1) * kAdaptiveStep;
  }
};

inline AdaptiveSchedule adaptive_schedule(const RenderSettings& s) {
  AdaptiveSchedule a;
  a.use = s.adaptive_sampling && s.samples > 0;
  if (!a.use) return a;
  float threshold = s.adaptive_threshold > 0.0f ? s.adaptive_threshold : std::fmax(0.001f, 1.0f / float(s.samples));
  a.min_samples = s.adaptive_min_samples > 0
                      ? std::max(4u, s.adaptive_min_samples)
                      : std::max(4u, uint32_t(std::ceil(16.0f / std::pow(threshold, 0.3f))));
  a.threshold = 5.0f * threshold;
  return a;
}

// Whether a pixel's samples agree well enough: its n samples summed in sum3, the half buffer's a of them
// in half3; exposure scales both as the image is seen.
CUDAPT_HD inline bool pixel_converged(const double* sum3, uint32_t n, const float* half3, uint32_t a, float exposure,
                                      float threshold) {
  if (a == 0 || a == n) return false;  // fewer than two samples: nothing to compare
  double difference = 0.0, intensity = 0.0;
  for (int c = 0; c < 3; ++c) {
    double all = sum3[c] / n * exposure, half = double(half3[c]) / a * exposure;
    difference += fabs(all - half);
    intensity += all;
  }
  // Cycles' normalisation: the square root of the brightness below 1 (where a display shows noise most),
  // the brightness itself above; a non-finite pixel never converges.
  double normalize = intensity < 1.0 ? sqrt(fmax(intensity, 0.0)) : intensity;
  double error = difference / (0.0001 + normalize);
  return error < double(threshold);
}

// Whether the pixel (x, y) may stop: it and its eight neighbours have all converged (converged: one byte a
// pixel, row-major, width x height).
CUDAPT_HD inline bool neighbourhood_converged(const uint8_t* converged, uint32_t width, uint32_t height, uint32_t x,
                                              uint32_t y) {
  uint32_t x0 = x > 0 ? x - 1 : x, x1 = x + 1 < width ? x + 1 : x;
  uint32_t y0 = y > 0 ? y - 1 : y, y1 = y + 1 < height ? y + 1 : y;
  for (uint32_t j = y0; j <= y1; ++j)
    for (uint32_t i = x0; i <= x1; ++i)
      if (!converged[size_t(j) * width + i]) return false;
  return true;
}

}  // namespace cudapt
