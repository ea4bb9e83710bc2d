cmake_minimum_required(VERSION 3.24)
project(cudapt LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(CUDAPT_PYTHON "Build the Python module cudapt._core" ON)
# A C++-only build of the core under AddressSanitizer and UBSan, with its own test program (CI runs it).
option(CUDAPT_SANITIZE "Build core/tests/sanitize_test with -fsanitize=address,undefined" OFF)

# The CPU's instruction set: x86-64-v2 (SSE4.2, POPCNT) on x86-64, the least Blender 4.2 and later run on.
# The CPU path runs 1.19x faster than on the original x86-64 (SSE2) with images bit for bit the same
# (no FMA contraction at this level; bench/NOTES.md, v0.4.9). Another level (or none: "") by -DCUDAPT_CPU_ARCH.
set(CUDAPT_CPU_ARCH "x86-64-v2" CACHE STRING "-march for the C++ code on x86-64 (empty: the compiler's default)")
if(CUDAPT_CPU_ARCH AND CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  include(CheckCXXCompilerFlag)
  check_cxx_compiler_flag("-march=${CUDAPT_CPU_ARCH}" CUDAPT_HAS_CPU_ARCH)
  if(CUDAPT_HAS_CPU_ARCH)
    add_compile_options($<$<COMPILE_LANGUAGE:CXX>:-march=${CUDAPT_CPU_ARCH}>)
  endif()
endif()

find_package(glm CONFIG REQUIRED)
find_package(Threads REQUIRED)
if(CUDAPT_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# The CUDA backend is built whenever nvcc is found (CUDAPT_CUDA=AUTO), required with ON, skipped with OFF.
set(CUDAPT_CUDA AUTO CACHE STRING "Build the CUDA backend: AUTO, ON or OFF")
set(CUDAPT_WITH_CUDA OFF)
if(NOT CUDAPT_CUDA STREQUAL "OFF")
  include(CheckLanguage)
  check_language(CUDA)
  if(CMAKE_CUDA_COMPILER)
    # Releases: the consumer cards users have (Turing .. Ada) and Hopper, plus PTX of the newest for
    # later architectures. The GPU machine builds with -DCMAKE_CUDA_ARCHITECTURES=90-real to stay fast.
    if(NOT DEFINED CMAKE_CUDA_ARCHITECTURES)
      set(CMAKE_CUDA_ARCHITECTURES "75-real;86-real;89-real;90")
    endif()
    enable_language(CUDA)
    set(CUDAPT_WITH_CUDA ON)
  elseif(CUDAPT_CUDA STREQUAL "ON")
    message(FATAL_ERROR "CUDAPT_CUDA=ON but no CUDA compiler was found")
  endif()
endif()
message(STATUS "cudapt: CUDA backend ${CUDAPT_WITH_CUDA}")

# The CPU traces meshes through Intel Embree's BVHs whenever Embree 3 is found (CUDAPT_EMBREE=AUTO; Debian's
# libembree-dev), required with ON, skipped with OFF (the shared BVH then serves the CPU too).
set(CUDAPT_EMBREE AUTO CACHE STRING "Trace meshes with Embree on the CPU: AUTO, ON or OFF")
set(CUDAPT_WITH_EMBREE OFF)
if(NOT CUDAPT_EMBREE STREQUAL "OFF")
  find_package(embree 3 CONFIG QUIET)
  if(embree_FOUND)
    set(CUDAPT_WITH_EMBREE ON)
  elseif(CUDAPT_EMBREE STREQUAL "ON")
    message(FATAL_ERROR "CUDAPT_EMBREE=ON but Embree 3 was not found (Debian: libembree-dev)")
  endif()
endif()
message(STATUS "cudapt: Embree ${CUDAPT_WITH_EMBREE}")

set(CUDAPT_CORE_SOURCES
  core/src/alias_table.cpp
  core/src/bvh_build.cpp
  core/src/environment_distribution.cpp
  core/src/film.cpp
  core/src/light_tree_build.cpp
  core/src/multi_backend.cpp
  core/src/renderer.cpp
  core/src/scene.cpp
  core/src/shader_programs.cpp
  core/src/world_program.cpp
  core/src/scene_lights.cpp
  core/src/cpu/cpu_backend.cpp
  core/src/cpu/thread_pool.cpp)
if(CUDAPT_WITH_CUDA)
  list(APPEND CUDAPT_CORE_SOURCES core/src/cuda/device_query.cu core/src/cuda/device_scene.cu
       core/src/cuda/cuda_backend.cu)
else()
  list(APPEND CUDAPT_CORE_SOURCES core/src/cuda/no_cuda.cpp)
endif()
if(CUDAPT_WITH_EMBREE)
  list(APPEND CUDAPT_CORE_SOURCES core/src/cpu/embree_bvh.cpp)
else()
  list(APPEND CUDAPT_CORE_SOURCES core/src/cpu/no_embree.cpp)
endif()

add_library(cudapt_core STATIC ${CUDAPT_CORE_SOURCES})
target_include_directories(cudapt_core PUBLIC core/include PRIVATE core/src)
target_link_libraries(cudapt_core PUBLIC glm::glm Threads::Threads)
if(CUDAPT_WITH_EMBREE)
  target_link_libraries(cudapt_core PUBLIC embree)
  target_compile_definitions(cudapt_core PUBLIC CUDAPT_HAS_EMBREE=1)
endif()
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(cudapt_core PRIVATE $<$<COMPILE_LANGUAGE:CXX>:-Wall -Wextra>)
endif()
if(CUDAPT_WITH_CUDA)
  set_target_properties(cudapt_core PROPERTIES CUDA_RUNTIME_LIBRARY Static CUDA_SEPARABLE_COMPILATION OFF)
  # GLM marks defaulted members __host__ __device__, which nvcc reports as warning 20012.
  target_compile_options(cudapt_core PRIVATE
    $<$<COMPILE_LANGUAGE:CUDA>:--expt-relaxed-constexpr -Xcudafe --diag_suppress=20012>)
endif()

if(CUDAPT_SANITIZE)
  add_executable(sanitize_test core/tests/sanitize_test.cpp)
  target_include_directories(sanitize_test PRIVATE core/src)
  target_link_libraries(sanitize_test PRIVATE cudapt_core)
endif()

if(CUDAPT_PYTHON)
  find_package(Python COMPONENTS Interpreter Development.Module REQUIRED)
  find_package(pybind11 CONFIG REQUIRED)
  pybind11_add_module(_core bindings/module.cpp bindings/convert.cpp bindings/bind_devices.cpp
                      bindings/bind_settings.cpp bindings/bind_scene.cpp bindings/bind_renderer.cpp
                      bindings/bind_probes.cpp)
  target_include_directories(_core PRIVATE core/src)
  target_link_libraries(_core PRIVATE cudapt_core)
  if(CUDAPT_WITH_CUDA)
    set_target_properties(_core PROPERTIES CUDA_RUNTIME_LIBRARY Static)
  endif()
  install(TARGETS _core LIBRARY DESTINATION cudapt)
  install(DIRECTORY addon/ DESTINATION cudapt PATTERN "__pycache__" EXCLUDE)
endif()
