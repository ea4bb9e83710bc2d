// RenderSettings: every field of CUDAPT_RENDER_SETTINGS (settings.h) as an attribute, enums by name, and the
// table itself (render_settings_table) from which Python builds its CLI flags, JSON keys and Blender
// properties.
#include "bind.h"

#include <type_traits>

#include "convert.h"
#include "renderer.h"

namespace cudapt::bindings {
namespace {

template <typename T>
void bind_field(py::class_<RenderSettings>& cls, const char* name, T RenderSettings::*field) {
  if constexpr (std::is_same_v<T, DeviceKind>) {
    cls.def_property(name, &device_name, &set_device);
  } else if constexpr (std::is_enum_v<T>) {
    cls.def_property(
        name, [field](const RenderSettings& s) { return choice_name(s.*field); },
        [field, name](RenderSettings& s, const std::string& v) { s.*field = choice_from<T>(name, v); });
  } else {
    cls.def_readwrite(name, field);
  }
}

template <typename T>
const char* kind_name() {
  if constexpr (std::is_same_v<T, bool>) return "bool";
  else if constexpr (std::is_same_v<T, float>) return "float";
  else if constexpr (std::is_same_v<T, DeviceKind>) return "device";
  else if constexpr (std::is_enum_v<T>) return "enum";
  else return "int";
}

template <typename T>
py::dict table_entry(const char* name, T value, double lo, double hi, const char* label, const char* help) {
  py::dict d;
  d["name"] = name;
  d["kind"] = kind_name<T>();
  d["label"] = label;
  d["help"] = help;
  if constexpr (std::is_enum_v<T>) {
    d["default"] = choice_name(value);
    py::list choices;
    SettingChoices c = setting_choices(T{});
    for (uint32_t i = 0; i < c.count; ++i) choices.append(py::make_tuple(c.items[i].name, c.items[i].label, c.items[i].help));
    d["choices"] = choices;
  } else {
    d["default"] = value;
    if constexpr (!std::is_same_v<T, bool>) {
      d["min"] = std::is_same_v<T, float> ? py::object(py::float_(lo)) : py::object(py::int_(int64_t(lo)));
      d["max"] = std::is_same_v<T, float> ? py::object(py::float_(hi)) : py::object(py::int_(int64_t(hi)));
    }
  }
  return d;
}

}  // namespace

void bind_settings(py::module_& m) {
  py::class_<RenderSettings> cls(m, "RenderSettings", "Every speed/accuracy switch (see the README's table).");
  cls.def(py::init<>()).def("validate", &validate_settings);
#define CUDAPT_BIND_SETTING(type, name, value, lo, hi, label, help) bind_field(cls, #name, &RenderSettings::name);
  CUDAPT_RENDER_SETTINGS(CUDAPT_BIND_SETTING)
#undef CUDAPT_BIND_SETTING
  m.def("render_settings_table", [] {
    py::list table;
#define CUDAPT_SETTING_ENTRY(type, name, value, lo, hi, label, help) \
  table.append(table_entry<type>(#name, value, lo, hi, label, help));
    CUDAPT_RENDER_SETTINGS(CUDAPT_SETTING_ENTRY)
#undef CUDAPT_SETTING_ENTRY
    return table;
  }, "Every render setting in declaration order: name, kind (int, float, bool, enum, device), default, min and "
     "max (numbers), choices (enums: name, label, help), label, help.");
}

}  // namespace cudapt::bindings
