// Python values -> core types for the bindings: numpy arrays checked for dtype and shape, names of
// enums, materials and rays. Every bad value is a SceneError naming the object and the field.
#pragma once

#include <pybind11/numpy.h>

#include <cudapt/ray.h>
#include <cudapt/settings.h>

#include <string>
#include <vector>

#include "bind.h"
#include "errors.h"
#include "scene.h"

namespace cudapt::bindings {

// Returns obj as a C-contiguous array of T with the given shape (-1: any); a wrong dtype or shape is a
// SceneError naming `what`.
template <typename T>
py::array_t<T, py::array::c_style> checked_array(const py::handle& obj, const std::string& what,
                                                 std::vector<py::ssize_t> shape) {
  py::array a = py::array::ensure(obj);
  if (!a) throw SceneError(what + ": expected a numpy array");
  if (!a.dtype().is(py::dtype::of<T>()))
    throw SceneError(what + ": dtype must be " + std::string(py::str(py::dtype::of<T>())) + ", got " +
                     std::string(py::str(a.dtype())));
  bool ok = a.ndim() == py::ssize_t(shape.size());
  for (size_t i = 0; ok && i < shape.size(); ++i) ok = shape[i] < 0 || a.shape(i) == shape[i];
  if (!ok) {
    std::string got = "(";
    for (py::ssize_t i = 0; i < a.ndim(); ++i) got += (i ? ", " : "") + std::to_string(a.shape(i));
    std::string want = "(";
    for (size_t i = 0; i < shape.size(); ++i) want += (i ? ", " : "") + (shape[i] < 0 ? std::string("N") : std::to_string(shape[i]));
    throw SceneError(what + ": shape must be " + want + "), got " + got + ")");
  }
  return py::array_t<T, py::array::c_style>::ensure(a);
}

Matrix4d to_matrix(const py::handle& obj, const std::string& what);
vec3 to_vec3(const py::handle& obj, const std::string& what);

ShapeKind shape_from(const std::string& s);
LightKind light_kind_from(const std::string& name, const std::string& s);
MaterialKind material_kind_from(const std::string& s);
// An enum setting's value by its name in settings.h's choices, and back (a bad name is a SceneError that
// lists the choices).
template <typename E>
const char* choice_name(E value) {
  SettingChoices c = setting_choices(E{});
  uint32_t i = uint32_t(value);
  return c.items[i < c.count ? i : 0].name;
}
template <typename E>
E choice_from(const char* setting, const std::string& name) {
  SettingChoices c = setting_choices(E{});
  std::string listed;
  for (uint32_t i = 0; i < c.count; ++i) {
    if (name == c.items[i].name) return E(i);
    listed += std::string(i == 0 ? "" : i + 1 == c.count ? " or " : ", ") + "'" + c.items[i].name + "'";
  }
  throw SceneError(std::string("settings: ") + setting + " must be " + listed + ", got '" + name + "'");
}
// "auto", "cpu", "cuda" (every visible device) or "cuda:0,2" (those, in that order).
std::string device_name(const RenderSettings& s);
void set_device(RenderSettings& s, const std::string& v);

// A Material from Scene.add_material's arguments; textures maps slot names to texture indices.
Material make_material(const std::string& name, const std::string& kind, py::handle base_color,
                       py::handle specular_color, py::handle emission, float ior, float roughness, float metallic,
                       float transmission, bool one_sided_emission, bool multiscatter, const py::dict& textures,
                       float normal_strength);
// The same from a dict of those keyword arguments (for the probes), with add_material's defaults.
Material make_material_from(const py::dict& d);
// A shader program from (code uint32 (N,), constants float32 (K, 4)), or none from None.
ShaderProgram to_program(const py::handle& program, const std::string& what);
// The instruction and mode tables by name (shader/program.h), for the add-on's compiler.
py::dict shader_tables();

// World-space rays (origins float64 (N, 3), directions float32 (N, 3), tmax float32 (N,) or None for
// unbounded) as rays relative to the scene's render origin, the space the backends trace in.
std::vector<Ray> render_space_rays(Scene& scene, py::handle origins, py::handle directions, py::handle tmax,
                                   const std::string& what);

// An (h, w, 4) float32 array that owns data, without a copy.
py::array_t<float> rgba_array(std::vector<float>&& data, uint32_t w, uint32_t h);

}  // namespace cudapt::bindings
