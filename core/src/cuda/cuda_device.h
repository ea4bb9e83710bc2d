// Querying CUDA devices. Built from device_query.cu when nvcc is found, from no_cuda.cpp otherwise;
// the CUDA runtime is linked statically and loads the driver only when first called, so importing the
// module never needs a driver.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

namespace cudapt {

struct CudaDeviceInfo {
  int index;
  std::string name;
  int compute_major, compute_minor;
  uint64_t total_memory, free_memory;
  int multiprocessors;
};

bool cuda_compiled();
// True when a usable device exists; otherwise why says what is missing (no driver, no device, ...).
bool cuda_available(std::string& why);
std::vector<CudaDeviceInfo> cuda_devices();
// Bytes of device memory cudapt's buffers and textures hold now, over every device (0 without CUDA).
uint64_t cuda_bytes_held();

}  // namespace cudapt
