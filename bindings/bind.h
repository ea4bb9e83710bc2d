// The parts of the module cudapt._core, one file each; module.cpp calls them in this order.
#pragma once

#include <pybind11/pybind11.h>
// Every file of the module sees the same casters (std::vector <-> list, ...), as pybind11 requires.
#include <pybind11/stl.h>

namespace cudapt::bindings {

namespace py = pybind11;

void bind_devices(py::module_& m);
void bind_settings(py::module_& m);
void bind_scene(py::module_& m);
void bind_renderer(py::module_& m);
void bind_probes(py::module_& m);

}  // namespace cudapt::bindings
