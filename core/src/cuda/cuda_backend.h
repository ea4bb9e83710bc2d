// The CUDA backend's factory; its kernels live in cuda_backend.cu (nvcc only).
#pragma once
#include <memory>

#include "../backend.h"

namespace cudapt {

// Throws DeviceError when the build has no CUDA backend or the device cannot be used.
std::unique_ptr<Backend> make_cuda_backend(int device);

}  // namespace cudapt
