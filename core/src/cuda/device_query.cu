#include <cuda_runtime.h>

#include "cuda_device.h"

namespace cudapt {

bool cuda_compiled() { return true; }

bool cuda_available(std::string& why) {
  int count = 0;
  cudaError_t err = cudaGetDeviceCount(&count);
  if (err != cudaSuccess) {
    why = std::string("cudaGetDeviceCount: ") + cudaGetErrorString(err);
    cudaGetLastError();  // clear the sticky-free error so later calls start clean
    return false;
  }
  if (count == 0) {
    why = "no CUDA device found";
    return false;
  }
  return true;
}

std::vector<CudaDeviceInfo> cuda_devices() {
  std::vector<CudaDeviceInfo> out;
  std::string why;
  if (!cuda_available(why)) return out;
  int count = 0;
  cudaGetDeviceCount(&count);
  for (int i = 0; i < count; ++i) {
    cudaDeviceProp prop;
    if (cudaGetDeviceProperties(&prop, i) != cudaSuccess) continue;
    size_t free_bytes = 0, total_bytes = 0;
    int previous = 0;
    cudaGetDevice(&previous);
    if (cudaSetDevice(i) == cudaSuccess) cudaMemGetInfo(&free_bytes, &total_bytes);
    cudaSetDevice(previous);
    out.push_back(CudaDeviceInfo{i, prop.name, prop.major, prop.minor, uint64_t(prop.totalGlobalMem),
                                 uint64_t(free_bytes), prop.multiProcessorCount});
  }
  return out;
}

}  // namespace cudapt
