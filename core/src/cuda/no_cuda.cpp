// Stand-ins for builds without nvcc: CUDA is never available.
#include "../errors.h"
#include "cuda_backend.h"
#include "cuda_device.h"

namespace cudapt {

bool cuda_compiled() { return false; }

bool cuda_available(std::string& why) {
  why = "this build has no CUDA backend (nvcc was not found when it was compiled)";
  return false;
}

std::vector<CudaDeviceInfo> cuda_devices() { return {}; }

uint64_t cuda_bytes_held() { return 0; }

TraceTiming cuda_trace_rays(Scene&, const std::vector<Ray>&, bool, int, std::vector<float>&) {
  throw DeviceError("this build has no CUDA backend (nvcc was not found when it was compiled)");
}

std::unique_ptr<Backend> make_cuda_backend(int) {
  throw DeviceError("this build has no CUDA backend (nvcc was not found when it was compiled)");
}

}  // namespace cudapt
