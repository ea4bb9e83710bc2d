// Every CUDA runtime call and kernel launch goes through these: a failure becomes a DeviceError naming
// the call, and the sticky-free error state is cleared so the process stays usable.
#pragma once
#include <cuda_runtime.h>

#include <string>

#include "../errors.h"

namespace cudapt {

inline void cuda_check(cudaError_t err, const char* call, const char* file, int line) {
  if (err == cudaSuccess) return;
  cudaGetLastError();  // clear a non-sticky error so later calls start clean
  throw DeviceError(std::string("CUDA error in ") + call + " (" + file + ":" + std::to_string(line) +
                    "): " + cudaGetErrorName(err) + ": " + cudaGetErrorString(err));
}

}  // namespace cudapt

#define CUDAPT_CUDA(call) ::cudapt::cuda_check((call), #call, __FILE__, __LINE__)
#define CUDAPT_CUDA_LAUNCH(what) ::cudapt::cuda_check(cudaGetLastError(), what, __FILE__, __LINE__)
