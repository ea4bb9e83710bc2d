// A typed device allocation that frees itself on every path out (errors and cancellation included).
#pragma once
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "cuda_check.h"

namespace cudapt {

// Bytes of device memory cudapt holds now, over every device (buffers and texture arrays): what the
// statistics report as device memory.
inline std::atomic<uint64_t>& device_bytes_held() {
  static std::atomic<uint64_t> bytes{0};
  return bytes;
}

template <typename T>
class DeviceBuffer {
 public:
  DeviceBuffer() = default;
  explicit DeviceBuffer(size_t count) { allocate(count); }
  ~DeviceBuffer() { release(); }
  DeviceBuffer(const DeviceBuffer&) = delete;
  DeviceBuffer& operator=(const DeviceBuffer&) = delete;
  DeviceBuffer(DeviceBuffer&& o) noexcept : data_(o.data_), count_(o.count_) {
    o.data_ = nullptr;
    o.count_ = 0;
  }
  DeviceBuffer& operator=(DeviceBuffer&& o) noexcept {
    if (this != &o) {
      release();
      data_ = o.data_;
      count_ = o.count_;
      o.data_ = nullptr;
      o.count_ = 0;
    }
    return *this;
  }

  void allocate(size_t count) {
    release();
    if (count == 0) return;
    CUDAPT_CUDA(cudaMalloc(reinterpret_cast<void**>(&data_), count * sizeof(T)));
    count_ = count;
    device_bytes_held() += count * sizeof(T);
  }
  void upload(const T* host, size_t count) {
    allocate(count);
    if (count) CUDAPT_CUDA(cudaMemcpy(data_, host, count * sizeof(T), cudaMemcpyHostToDevice));
  }
  void upload(const std::vector<T>& host) { upload(host.data(), host.size()); }
  void download(std::vector<T>& host) const {
    host.resize(count_);
    download(host.data());
  }
  // Into host memory of size() elements that the caller owns.
  void download(T* host) const {
    if (count_) CUDAPT_CUDA(cudaMemcpy(host, data_, count_ * sizeof(T), cudaMemcpyDeviceToHost));
  }
  void zero() {
    if (count_) CUDAPT_CUDA(cudaMemset(data_, 0, count_ * sizeof(T)));
  }
  void release() {
    if (data_) {
      cudaFree(data_);  // cannot fail usefully here; errors surface on the next checked call
      device_bytes_held() -= count_ * sizeof(T);
    }
    data_ = nullptr;
    count_ = 0;
  }

  T* data() const { return data_; }
  size_t size() const { return count_; }

 private:
  T* data_ = nullptr;
  size_t count_ = 0;
};

// Page-locked host memory, so device-to-host copies into it are truly asynchronous.
template <typename T>
class PinnedBuffer {
 public:
  PinnedBuffer() = default;
  ~PinnedBuffer() { release(); }
  PinnedBuffer(const PinnedBuffer&) = delete;
  PinnedBuffer& operator=(const PinnedBuffer&) = delete;
  void allocate(size_t count) {
    release();
    if (count == 0) return;
    CUDAPT_CUDA(cudaMallocHost(reinterpret_cast<void**>(&data_), count * sizeof(T)));
  }
  void release() {
    if (data_) cudaFreeHost(data_);
    data_ = nullptr;
  }
  T* data() const { return data_; }

 private:
  T* data_ = nullptr;
};

}  // namespace cudapt
