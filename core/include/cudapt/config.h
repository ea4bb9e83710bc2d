// Compilation environment shared by every header of the core: the host/device qualifier and GLM.
#pragma once

#if defined(__CUDACC__)
#define CUDAPT_HD __host__ __device__
#else
#define CUDAPT_HD
#endif

// GLM is used in device code too; its functions carry __host__ __device__ under nvcc.
#define GLM_FORCE_XYZW_ONLY
#include <glm/glm.hpp>

#include <cstdint>
