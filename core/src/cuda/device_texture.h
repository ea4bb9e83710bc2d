// An image on the device for the shared texture code (texture.h): a CUDA array read through a texture
// object with point filtering (the shared code filters), plus a plain copy for the fallback path.
// Frees itself on every path out.
#pragma once
#include <cudapt/texture.h>

#include "device_buffer.h"

namespace cudapt {

class DeviceTexture {
 public:
  DeviceTexture() = default;
  DeviceTexture(const DeviceTexture&) = delete;
  DeviceTexture& operator=(const DeviceTexture&) = delete;
  ~DeviceTexture() { release(); }

  // Uploads the host image of `host` and returns the view kernels read it through.
  TextureView upload(const TextureView& host) {
    release();
    pixels_.upload(host.pixels, size_t(host.width) * host.height);
    cudaChannelFormatDesc desc = cudaCreateChannelDesc<float4>();
    CUDAPT_CUDA(cudaMallocArray(&array_, &desc, host.width, host.height));
    array_bytes_ = size_t(host.width) * host.height * sizeof(vec4);
    device_bytes_held() += array_bytes_;
    CUDAPT_CUDA(cudaMemcpy2DToArray(array_, 0, 0, host.pixels, host.width * sizeof(vec4), host.width * sizeof(vec4),
                                    host.height, cudaMemcpyHostToDevice));
    cudaResourceDesc res = {};
    res.resType = cudaResourceTypeArray;
    res.res.array.array = array_;
    cudaTextureDesc tex = {};
    // Texel indices are wrapped by the shared code; the hardware only ever sees texel centres.
    tex.addressMode[0] = tex.addressMode[1] = cudaAddressModeClamp;
    tex.filterMode = cudaFilterModePoint;
    tex.readMode = cudaReadModeElementType;
    tex.normalizedCoords = 1;
    CUDAPT_CUDA(cudaCreateTextureObject(&object_, &res, &tex, nullptr));
    TextureView view = host;
    view.pixels = pixels_.data();
    view.texture = uint64_t(object_);
    return view;
  }

 private:
  void release() {
    if (object_) cudaDestroyTextureObject(object_);
    if (array_) {
      cudaFreeArray(array_);
      device_bytes_held() -= array_bytes_;
    }
    object_ = 0;
    array_ = nullptr;
    pixels_.release();
  }
  DeviceBuffer<vec4> pixels_;
  cudaArray_t array_ = nullptr;
  size_t array_bytes_ = 0;
  cudaTextureObject_t object_ = 0;
};

}  // namespace cudapt
