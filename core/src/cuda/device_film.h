// The film on the device (laid out as FilmTarget, wavefront_kernels.cuh) and what adaptive sampling keeps
// beside it: which pixels have converged and the list of those still sampling. The host's Film gets the
// sums back by download; a progressive pass reads the mean image resolved on the device.
#pragma once
#include <algorithm>

#include "../film.h"
#include "adaptive_kernels.cuh"
#include "device_buffer.h"
#include "wavefront_kernels.cuh"

namespace cudapt {

class DeviceFilm {
 public:
  // Sized for width x height and cleared, with pass sums or without; left as it is when that is unchanged.
  void ensure(uint32_t width, uint32_t height, bool passes) {
    if (width_ == width && height_ == height && sums_.size() && (pass_sums_.size() > 0) == passes) return;
    width_ = width;
    height_ = height;
    size_t pixels = size_t(width) * height;
    sums_.allocate(pixels * 3);
    counts_.allocate(pixels);
    half_sums_.allocate(pixels * 3);
    half_counts_.allocate(pixels);
    dropped_.allocate(1);
    sums_.zero();
    counts_.zero();
    half_sums_.zero();
    half_counts_.zero();
    dropped_.zero();
    if (passes) {
      pass_sums_.allocate(pixels * kPassFloats);
      pass_sums_.zero();
    } else {
      pass_sums_.release();
    }
  }

  bool empty() const { return !sums_.size(); }  // nothing rendered yet
  size_t pixel_count() const { return size_t(width_) * height_; }

  FilmTarget target() const {
    return FilmTarget{sums_.data(),      counts_.data(), half_sums_.data(), half_counts_.data(),
                      pass_sums_.data(), dropped_.data(), width_};
  }

  // The sums into the host film's own storage (same size: ensure made it so).
  void download(Film& film) const {
    Film::Storage storage = film.storage();
    sums_.download(storage.sums);
    counts_.download(storage.counts);
    half_sums_.download(storage.half_sums);
    half_counts_.download(storage.half_counts);
    if (storage.pass_sums && pass_sums_.size()) pass_sums_.download(storage.pass_sums);
    download_dropped(film);
  }

  // Each pixel's mean as RGBA into rgba (pixel_count() of them), with film's exposure and alpha.
  void read_image(Film& film, float* rgba) {
    size_t n = pixel_count();
    if (image_.size() != n) {
      image_.allocate(n);
      image_host_.allocate(n);
    }
    const double* pass_sums = film.transparent() && pass_sums_.size() ? pass_sums_.data() : nullptr;
    mean_kernel<<<blocks(n), kBlock>>>(uint32_t(n), sums_.data(), counts_.data(), pass_sums, film.exposure(),
                                       image_.data());
    CUDAPT_CUDA_LAUNCH("mean_kernel");
    // Into page-locked memory: a full-speed copy, then one host copy into the caller's image.
    CUDAPT_CUDA(cudaMemcpy(image_host_.data(), image_.data(), n * sizeof(float4), cudaMemcpyDeviceToHost));
    std::copy_n(&image_host_.data()->x, 4 * n, rgba);
    download_dropped(film);
  }

  // Adaptive sampling's check (pixels: every pixel once, in schedule order): re-tests the pixels not yet
  // converged, stops those whose neighbourhood has, and selects the others, in order, as sampling_pixels().
  // Returns their number.
  uint32_t update_convergence(const uint2* pixels, float exposure, float threshold) {
    uint32_t n = uint32_t(pixel_count());
    if (converged_.size() != n) {
      converged_.allocate(n);
      converged_.zero();
      stopped_.allocate(n);
      sampling_.allocate(n);
      sampling_pixels_.allocate(n);
      sampling_count_.allocate(1);
      size_t bytes = 0;
      select_sampling(nullptr, bytes, pixels, sampling_.data(), sampling_pixels_.data(), sampling_count_.data(), n);
      select_temp_.allocate(bytes);
    }
    convergence_kernel<<<blocks(n), kBlock>>>(n, sums_.data(), counts_.data(), half_sums_.data(), half_counts_.data(),
                                              exposure, threshold, converged_.data());
    CUDAPT_CUDA_LAUNCH("convergence_kernel");
    dilate_kernel<<<blocks(n), kBlock>>>(n, pixels, converged_.data(), width_, height_, stopped_.data(),
                                         sampling_.data());
    CUDAPT_CUDA_LAUNCH("dilate_kernel");
    std::swap(converged_, stopped_);
    size_t bytes = select_temp_.size();
    select_sampling(select_temp_.data(), bytes, pixels, sampling_.data(), sampling_pixels_.data(),
                    sampling_count_.data(), n);
    sampling_count_.download(&sampling_count_host_);
    adaptive_ = true;
    return sampling_count_host_;
  }
  // A check has run: renders take sampling_pixels() only.
  bool adaptive() const { return adaptive_; }
  const uint2* sampling_pixels() const { return sampling_pixels_.data(); }
  uint32_t sampling_count() const { return sampling_count_host_; }

 private:
  static uint32_t blocks(size_t n) { return uint32_t((n + kBlock - 1) / kBlock); }
  void download_dropped(Film& film) const {
    unsigned long long dropped = 0;
    dropped_.download(&dropped);
    film.set_dropped(dropped);
  }

  uint32_t width_ = 0, height_ = 0;
  DeviceBuffer<double> sums_;
  DeviceBuffer<uint32_t> counts_;
  DeviceBuffer<float> half_sums_;  // Film's half buffer: every other sample of each pixel
  DeviceBuffer<uint32_t> half_counts_;
  DeviceBuffer<double> pass_sums_;  // only when render passes are asked for
  DeviceBuffer<unsigned long long> dropped_;
  DeviceBuffer<float4> image_;  // the streamed image (mean_kernel)
  PinnedBuffer<float4> image_host_;
  // Per pixel (row-major) the converged flags and the next check's; per entry of the pixel list whether it
  // still samples; those pixels, and their number (also on the host).
  DeviceBuffer<uint8_t> converged_, stopped_, sampling_;
  DeviceBuffer<uint2> sampling_pixels_;
  DeviceBuffer<uint32_t> sampling_count_;
  DeviceBuffer<uint8_t> select_temp_;
  uint32_t sampling_count_host_ = 0;
  bool adaptive_ = false;
};

}  // namespace cudapt
