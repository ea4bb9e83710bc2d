#include "film.h"

#include <algorithm>

#include <cudapt/adaptive.h>

namespace cudapt {

Film::Film(uint32_t width, uint32_t height, bool passes, bool transparent, float exposure)
    : width_(width), height_(height), sum_(size_t(width) * height * 3, 0.0), count_(size_t(width) * height, 0),
      half_sum_(size_t(width) * height * 3, 0.0f), half_count_(size_t(width) * height, 0),
      pass_sum_(passes ? size_t(width) * height * kPassFloats : 0, 0.0), transparent_(transparent && passes),
      exposure_(exposure) {}

void Film::read_passes(const TileRect& rect, float* out) const {
  for (uint32_t j = 0; j < rect.h; ++j)
    for (uint32_t i = 0; i < rect.w; ++i) {
      size_t p = size_t(rect.y + j) * width_ + rect.x + i;
      double inv = count_[p] ? 1.0 / count_[p] : 0.0;
      float* o = out + kPassFloats * (size_t(j) * rect.w + i);
      for (uint32_t k = 0; k < kPassFloats; ++k) o[k] = pass_sum_.empty() ? 0.0f : float(pass_sum_[kPassFloats * p + k] * inv);
    }
}

void Film::copy(const Film& from, const TileRect& rect) {
  for (uint32_t j = 0; j < rect.h; ++j) {
    size_t p = size_t(rect.y + j) * width_ + rect.x;
    std::copy_n(from.sum_.begin() + 3 * p, 3 * size_t(rect.w), sum_.begin() + 3 * p);
    std::copy_n(from.count_.begin() + p, rect.w, count_.begin() + p);
    std::copy_n(from.half_sum_.begin() + 3 * p, 3 * size_t(rect.w), half_sum_.begin() + 3 * p);
    std::copy_n(from.half_count_.begin() + p, rect.w, half_count_.begin() + p);
    if (!pass_sum_.empty() && !from.pass_sum_.empty())
      std::copy_n(from.pass_sum_.begin() + kPassFloats * p, kPassFloats * size_t(rect.w), pass_sum_.begin() + kPassFloats * p);
  }
}

void Film::sum_of(const std::vector<const Film*>& parts) {
  std::fill(sum_.begin(), sum_.end(), 0.0);
  std::fill(count_.begin(), count_.end(), 0u);
  std::fill(half_sum_.begin(), half_sum_.end(), 0.0f);
  std::fill(half_count_.begin(), half_count_.end(), 0u);
  std::fill(pass_sum_.begin(), pass_sum_.end(), 0.0);
  uint64_t dropped = 0;
  for (const Film* part : parts) {
    for (size_t i = 0; i < sum_.size(); ++i) sum_[i] += part->sum_[i];
    for (size_t i = 0; i < count_.size(); ++i) count_[i] += part->count_[i];
    for (size_t i = 0; i < half_sum_.size(); ++i) half_sum_[i] += part->half_sum_[i];
    for (size_t i = 0; i < half_count_.size(); ++i) half_count_[i] += part->half_count_[i];
    if (part->pass_sum_.size() == pass_sum_.size())
      for (size_t i = 0; i < pass_sum_.size(); ++i) pass_sum_[i] += part->pass_sum_[i];
    dropped += part->dropped();
  }
  dropped_ = dropped;
}

bool Film::pixel_error(size_t p, double& error) const {
  uint32_t n = count_[p], a = half_count_[p];
  if (a == 0 || a == n) return false;  // fewer than two samples: no estimate here
  double total = 0.0;
  for (int c = 0; c < 3; ++c) {
    double half_a = half_sum_[3 * p + c] / a;
    double half_b = (sum_[3 * p + c] - half_sum_[3 * p + c]) / (n - a);
    double d = half_a - half_b;
    // Var(mean) = d^2 / 4 for halves of n / 2 samples each (the general weights for unequal ones).
    double variance = d * d * (double(a) * (n - a)) / (double(n) * n);
    // Relative to the true value squared, estimated without bias as mean^2 - Var(mean): the noisy mean's
    // own square would grow with the noise and call a firefly's pixel fine.
    double mean = sum_[3 * p + c] / n;
    total += variance / (std::max(mean * mean - variance, 0.0) + 0.01);
  }
  error = total / 3.0;
  return true;
}

double Film::error_estimate() const {
  double total = 0.0, error;
  size_t pixels = 0;
  for (size_t p = 0; p < count_.size(); ++p)
    if (pixel_error(p, error)) {
      total += error;
      ++pixels;
    }
  return pixels ? total / pixels : 0.0;
}

std::vector<float> Film::pixel_errors() const {
  std::vector<float> out(count_.size(), 0.0f);
  double error;
  for (size_t p = 0; p < count_.size(); ++p)
    if (pixel_error(p, error)) out[p] = float(error);
  return out;
}

uint64_t Film::update_convergence(float threshold) {
  size_t pixels = count_.size();
  if (converged_.empty()) converged_.assign(pixels, 0);
  for (size_t p = 0; p < pixels; ++p)
    if (!converged_[p])
      converged_[p] = pixel_converged(&sum_[3 * p], count_[p], &half_sum_[3 * p], half_count_[p], exposure_, threshold);
  spare_.resize(pixels);
  uint64_t active = 0;
  for (uint32_t y = 0; y < height_; ++y)
    for (uint32_t x = 0; x < width_; ++x) {
      bool stop = neighbourhood_converged(converged_.data(), width_, height_, x, y);
      spare_[size_t(y) * width_ + x] = stop;
      active += !stop;
    }
  converged_.swap(spare_);
  return active;
}

void Film::read(const TileRect& rect, float* out) const {
  for (uint32_t j = 0; j < rect.h; ++j)
    for (uint32_t i = 0; i < rect.w; ++i) {
      size_t p = size_t(rect.y + j) * width_ + rect.x + i;
      const double* passes = transparent_ ? &pass_sum_[kPassFloats * p] : nullptr;
      pixel_mean(&sum_[3 * p], count_[p], passes, exposure_, out + 4 * (size_t(j) * rect.w + i));
    }
}

}  // namespace cudapt
