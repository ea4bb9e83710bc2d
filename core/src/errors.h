// Typed errors of the host core. The bindings map them to cudapt.SceneError / cudapt.DeviceError;
// messages name the object, the field and the value.
#pragma once
#include <stdexcept>
#include <string>

namespace cudapt {

struct SceneError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct DeviceError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace cudapt
