// The accumulation film: per pixel a double-precision sum of sample radiance and a sample count, so a
// million samples add without drift and every pixel's sum is formed in sample order (deterministic).
// Samples that are NaN or Inf are dropped and counted, never accumulated. Beside them, the sum and count
// of half of them (Cycles' half buffer, in_half_buffer), whose difference from the rest estimates the
// error (error_estimate()).
#pragma once
#include <cudapt/math.h>
#include <cudapt/passes.h>
#include <cudapt/pixel_mean.h>

#include <atomic>
#include <vector>

namespace cudapt {

struct TileRect {
  uint32_t x, y, w, h;
  bool operator==(const TileRect& o) const { return x == o.x && y == o.y && w == o.w && h == o.h; }
};

class Film {
 public:
  // passes: also keep the render passes of passes.h (kPassFloats sums per pixel); transparent: the
  // image's alpha is the Alpha pass (needs passes); exposure scales the image read (not the passes).
  Film(uint32_t width, uint32_t height, bool passes = false, bool transparent = false, float exposure = 1.0f);

  // Not thread-safe per pixel: callers give each pixel to one thread at a time (tiles are disjoint).
  // passes: the sample's render passes, for a film that keeps them; they count with the radiance (a
  // dropped sample drops both).
  void add(uint32_t x, uint32_t y, vec3 radiance, const PathPasses* passes = nullptr) {
    if (!is_finite(radiance)) {
      dropped_.fetch_add(1, std::memory_order_relaxed);
      return;
    }
    size_t i = size_t(y) * width_ + x;
    sum_[3 * i + 0] += radiance.x;
    sum_[3 * i + 1] += radiance.y;
    sum_[3 * i + 2] += radiance.z;
    if (in_half_buffer(count_[i])) add_half(i, radiance);
    count_[i] += 1;
    if (passes) {
      float values[kPassFloats];
      pass_values(*passes, values);
      for (uint32_t k = 0; k < kPassFloats; ++k) pass_sum_[kPassFloats * i + k] += values[k];
    }
  }

  // The mean of each pixel of rect as float32 RGBA (alpha 1 unless transparent), row 0 at the top, into
  // out (w*h*4).
  void read(const TileRect& rect, float* out) const;

  // The per-pixel means of the render passes of rect, kPassFloats floats a pixel, row 0 at the top.
  void read_passes(const TileRect& rect, float* out) const;
  bool has_passes() const { return !pass_sum_.empty(); }
  // Samples each pixel has taken (row-major, row 0 at the top): fewer where adaptive sampling stopped it.
  const std::vector<uint32_t>& sample_counts() const { return count_; }
  bool transparent() const { return transparent_; }
  float exposure() const { return exposure_; }

  // The image's relative mean squared error, estimated from the two halves of each pixel's samples: the
  // mean over pixels and channels of Var(mean) / (mean^2 - Var(mean) + 0.01), Var(mean) from the halves'
  // difference ((half A - half B)^2 / 4 for equal halves): the same measure (and offset) as
  // bench/tradeoff.py's relMSE against a reference. 0 before two samples a pixel.
  double error_estimate() const;
  // Each pixel's own estimate of the same (row-major, row 0 at the top; 0 before two samples): the Noise
  // pass.
  std::vector<float> pixel_errors() const;

  // Adaptive sampling (adaptive.h): re-checks every pixel not yet converged against threshold, then keeps
  // sampling the neighbours of those that have not, and returns how many pixels still need samples.
  uint64_t update_convergence(float threshold);
  // Whether pixel (x, y) takes more samples: always, until update_convergence has run.
  bool needs_samples(uint32_t x, uint32_t y) const {
    return converged_.empty() || !converged_[size_t(y) * width_ + x];
  }

  // Host memory a film of this kind takes per pixel (sums, count, half buffer, the passes' sums).
  static size_t bytes_per_pixel(bool passes) {
    return 3 * sizeof(double) + sizeof(uint32_t) + 3 * sizeof(float) + sizeof(uint32_t) +
           (passes ? kPassFloats * sizeof(double) : 0);
  }

  // The whole film's storage, for a device backend to copy its own accumulation straight in (no
  // temporary copy per pass): sums (3 a pixel), counts, pass sums (kPassFloats a pixel; null without),
  // the half buffer's sums (3 a pixel, float: an estimate's precision) and counts.
  struct Storage {
    double* sums;
    uint32_t* counts;
    double* pass_sums;
    float* half_sums;
    uint32_t* half_counts;
  };
  Storage storage() {
    return Storage{sum_.data(), count_.data(), pass_sum_.empty() ? nullptr : pass_sum_.data(), half_sum_.data(),
                   half_count_.data()};
  }
  void set_dropped(uint64_t dropped) { dropped_ = dropped; }
  // Copies rect from another film of the same size (a tile one device rendered alone).
  void copy(const Film& from, const TileRect& rect);
  // Replaces the whole film by the sum of parts (per pixel: sums and sample counts add, so every device's
  // samples count in proportion to how many it took).
  void sum_of(const std::vector<const Film*>& parts);

  uint32_t width() const { return width_; }
  uint32_t height() const { return height_; }
  uint64_t dropped() const { return dropped_.load(); }

 private:
  // Pixel p's relative MSE estimate into error; false before it has two samples.
  bool pixel_error(size_t p, double& error) const;
  void add_half(size_t i, vec3 radiance) {
    half_sum_[3 * i + 0] += radiance.x;
    half_sum_[3 * i + 1] += radiance.y;
    half_sum_[3 * i + 2] += radiance.z;
    half_count_[i] += 1;
  }

  uint32_t width_, height_;
  std::vector<double> sum_;
  std::vector<uint32_t> count_;
  std::vector<float> half_sum_;
  std::vector<uint32_t> half_count_;
  std::vector<double> pass_sum_;
  std::vector<uint8_t> converged_, spare_;  // adaptive sampling's flags (empty until its first check)
  bool transparent_;
  float exposure_;
  std::atomic<uint64_t> dropped_{0};
};

}  // namespace cudapt
