// Per-path state kept as a structure of arrays. An array of 84-byte PathStates makes every 4-byte
// field access of a warp touch 32 cache lines; here element i of a struct T is cut into 16-byte words
// (a 4-byte tail for what is left), and word w of every element sits in its own array, so a warp's load
// or store of one word is one coalesced 512-byte (or 128-byte) access. Kernels copy the words they need
// into a local T, work on it in registers, and write back the words they changed.
#pragma once
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <type_traits>

#include "device_buffer.h"

namespace cudapt {

template <typename T>
struct SoaSpan {
  static_assert(std::is_trivially_copyable<T>::value && sizeof(T) % 4 == 0, "T must be copyable 4-byte words");
  static constexpr size_t kWide = sizeof(T) / 16;                 // 16-byte words
  static constexpr size_t kWords = kWide + (sizeof(T) % 16) / 4;  // then 4-byte words

  char* base = nullptr;
  size_t count = 0;

  __device__ static constexpr size_t word_offset(size_t w) { return w < kWide ? 16 * w : 16 * kWide + 4 * (w - kWide); }
  __device__ static constexpr size_t word_size(size_t w) { return w < kWide ? 16 : 4; }
  __device__ char* word_address(size_t w, size_t i) const {
    return w < kWide ? base + (w * count + i) * 16 : base + 16 * kWide * count + ((w - kWide) * count + i) * 4;
  }

  // Copies the words of element i that overlap the bytes [begin, end) of T into `local`.
  __device__ void load(size_t i, T& local, size_t begin = 0, size_t end = sizeof(T)) const {
    char* bytes = reinterpret_cast<char*>(&local);
#pragma unroll
    for (size_t w = 0; w < kWords; ++w) {
      if (word_offset(w) >= end || word_offset(w) + word_size(w) <= begin) continue;
      if (w < kWide) {
        float4 v = *reinterpret_cast<const float4*>(word_address(w, i));
        memcpy(bytes + word_offset(w), &v, 16);
      } else {
        uint32_t v = *reinterpret_cast<const uint32_t*>(word_address(w, i));
        memcpy(bytes + word_offset(w), &v, 4);
      }
    }
  }

  // Writes the words of `local` that overlap the bytes [begin, end) of T to element i.
  __device__ void store(size_t i, const T& local, size_t begin = 0, size_t end = sizeof(T)) const {
    const char* bytes = reinterpret_cast<const char*>(&local);
#pragma unroll
    for (size_t w = 0; w < kWords; ++w) {
      if (word_offset(w) >= end || word_offset(w) + word_size(w) <= begin) continue;
      if (w < kWide) {
        float4 v;
        memcpy(&v, bytes + word_offset(w), 16);
        *reinterpret_cast<float4*>(word_address(w, i)) = v;
      } else {
        uint32_t v;
        memcpy(&v, bytes + word_offset(w), 4);
        *reinterpret_cast<uint32_t*>(word_address(w, i)) = v;
      }
    }
  }
};

// The device allocation behind a SoaSpan<T>: count elements, sizeof(T) bytes each.
template <typename T>
class SoaBuffer {
 public:
  void allocate(size_t count) {
    bytes_.allocate(count * sizeof(T));
    count_ = count;
  }
  size_t size() const { return count_; }
  SoaSpan<T> span() const { return SoaSpan<T>{bytes_.data(), count_}; }

 private:
  DeviceBuffer<char> bytes_;
  size_t count_ = 0;
};

}  // namespace cudapt
