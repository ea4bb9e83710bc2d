#include <cuda_runtime.h>

#include "cuda_device.h"
#include "device_buffer.h"

namespace cudapt {

bool cuda_compiled() { return true; }

uint64_t cuda_bytes_held() { return device_bytes_held().load(); }

bool cuda_available(std::string& why) {
  int count = 0;
  cudaError_t err = cudaGetDeviceCount(&count);
  if (err != cudaSuccess) {
    cudaGetLastError();  // clear the sticky-free error so later calls start clean
    // Without any NVIDIA driver the runtime says "driver version is insufficient": tell the two apart
    // (cudaDriverGetVersion gives 0 where no driver is installed).
    int driver = 0;
    cudaDriverGetVersion(&driver);
    auto version = [](int v) { return std::to_string(v / 1000) + "." + std::to_string(v % 1000 / 10); };
    if (err == cudaErrorInsufficientDriver && driver == 0)
      why = "no NVIDIA driver found";
    else if (err == cudaErrorInsufficientDriver)
      why = "the NVIDIA driver supports CUDA " + version(driver) + ", older than the CUDA " + version(CUDART_VERSION) +
            " this build needs: update the driver";
    else
      why = std::string("cudaGetDeviceCount: ") + cudaGetErrorString(err);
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
