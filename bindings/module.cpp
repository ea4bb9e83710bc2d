// cudapt._core: numpy <-> core types, the GIL released around native work, C++ errors mapped to
// cudapt's exception classes. No rendering logic lives here; each class's bindings have their own file
// (bind.h).
#include <pybind11/pybind11.h>

#include <string>

#include "bind.h"
#include "errors.h"

namespace py = pybind11;

namespace {

PyObject* g_error = nullptr;
PyObject* g_scene_error = nullptr;
PyObject* g_device_error = nullptr;

PyObject* make_exception(py::module_& m, const char* name, PyObject* bases, const char* doc) {
  std::string qualified = std::string("cudapt._core.") + name;
  PyObject* cls = PyErr_NewExceptionWithDoc(qualified.c_str(), doc, bases, nullptr);
  if (!cls) throw py::error_already_set();
  m.add_object(name, py::handle(cls));
  return cls;
}

}  // namespace

PYBIND11_MODULE(_core, m) {
  m.doc() = "cudapt native core: scene building, BVH, CPU (and CUDA) rendering";

  g_error = make_exception(m, "Error", PyExc_Exception, "Base class of cudapt's errors.");
  py::tuple scene_bases = py::make_tuple(py::handle(g_error), py::handle(PyExc_ValueError));
  g_scene_error = make_exception(m, "SceneError", scene_bases.ptr(), "A scene or setting cannot be rendered.");
  py::tuple device_bases = py::make_tuple(py::handle(g_error), py::handle(PyExc_RuntimeError));
  g_device_error = make_exception(m, "DeviceError", device_bases.ptr(), "A device failed or is missing.");
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const cudapt::SceneError& e) {
      PyErr_SetString(g_scene_error, e.what());
    } catch (const cudapt::DeviceError& e) {
      PyErr_SetString(g_device_error, e.what());
    }
  });

  cudapt::bindings::bind_devices(m);
  cudapt::bindings::bind_settings(m);
  cudapt::bindings::bind_scene(m);
  cudapt::bindings::bind_renderer(m);
  cudapt::bindings::bind_probes(m);
}
