// Stand-ins for builds without nvcc: CUDA is never available.
#include "cuda_device.h"

namespace cudapt {

bool cuda_compiled() { return false; }

bool cuda_available(std::string& why) {
  why = "this build has no CUDA backend (nvcc was not found when it was compiled)";
  return false;
}

std::vector<CudaDeviceInfo> cuda_devices() { return {}; }

}  // namespace cudapt
