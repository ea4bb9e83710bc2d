// cudapt._core: numpy <-> core types, the GIL released around native work, C++ errors mapped to
// cudapt's exception classes. No rendering logic lives here.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cudapt/bsdf.h>
#include <cudapt/camera.h>
#include <cudapt/traversal.h>

#include "cuda/cuda_backend.h"
#include "cuda/cuda_device.h"
#include "errors.h"
#include "fake_device.h"
#include "multi_backend.h"
#include "renderer.h"
#include "scene.h"

namespace py = pybind11;
using namespace cudapt;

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

// Returns arr as a C-contiguous array of T with the given shape (-1: any); a wrong dtype or shape is a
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

Matrix4d to_matrix(const py::handle& obj, const std::string& what) {
  auto a = checked_array<double>(obj, what, {4, 4});
  auto r = a.unchecked<2>();
  Matrix4d m;
  for (int row = 0; row < 4; ++row)
    for (int col = 0; col < 4; ++col) m[col][row] = r(row, col);
  return m;
}

vec3 to_vec3(const py::handle& obj, const std::string& what) {
  auto seq = py::cast<std::vector<double>>(obj);
  if (seq.size() != 3) throw SceneError(what + ": expected 3 numbers, got " + std::to_string(seq.size()));
  return vec3(float(seq[0]), float(seq[1]), float(seq[2]));
}

ShapeKind shape_from(const std::string& s) {
  if (s == "mesh") return ShapeKind::kMesh;
  if (s == "sphere") return ShapeKind::kSphere;
  if (s == "box") return ShapeKind::kBox;
  if (s == "quad") return ShapeKind::kQuad;
  throw SceneError("unknown shape '" + s + "' (expected mesh, sphere, box or quad)");
}

LightKind light_kind_from(const std::string& name, const std::string& s) {
  if (s == "point") return LightKind::kPoint;
  if (s == "spot") return LightKind::kSpot;
  if (s == "sun") return LightKind::kSun;
  if (s == "rectangle") return LightKind::kRectangle;
  if (s == "ellipse") return LightKind::kEllipse;
  throw SceneError("light '" + name + "': unknown kind '" + s + "' (expected point, spot, sun, rectangle or ellipse)");
}

MaterialKind material_kind_from(const std::string& s) {
  if (s == "diffuse") return MaterialKind::kDiffuse;
  if (s == "mirror") return MaterialKind::kMirror;
  if (s == "dielectric") return MaterialKind::kDielectric;
  if (s == "emission") return MaterialKind::kEmission;
  if (s == "principled") return MaterialKind::kPrincipled;
  throw SceneError("unknown material kind '" + s + "' (expected diffuse, mirror, dielectric, principled or emission)");
}

const char* fresnel_name(FresnelModel f) { return f == FresnelModel::kSchlick ? "schlick" : "exact"; }
FresnelModel fresnel_from(const std::string& s) {
  if (s == "exact") return FresnelModel::kExact;
  if (s == "schlick") return FresnelModel::kSchlick;
  throw SceneError("settings: fresnel must be 'exact' or 'schlick', got '" + s + "'");
}
const char* sampler_name(Sampler s) {
  switch (s) {
    case Sampler::kSobol: return "sobol";
    case Sampler::kCis565: return "cis565";
    case Sampler::kCis565FastHash: return "cis565_fasthash";
    default: return "independent";
  }
}
Sampler sampler_from(const std::string& s) {
  if (s == "independent") return Sampler::kIndependent;
  if (s == "sobol") return Sampler::kSobol;
  if (s == "cis565") return Sampler::kCis565;
  if (s == "cis565_fasthash") return Sampler::kCis565FastHash;
  throw SceneError("settings: sampler must be 'independent', 'sobol', 'cis565' or 'cis565_fasthash', got '" + s + "'");
}
// "auto", "cpu", "cuda" (every visible device) or "cuda:0,2" (those, in that order).
std::string device_name(const RenderSettings& s) {
  if (s.device == DeviceKind::kCpu) return "cpu";
  if (s.device == DeviceKind::kAuto) return "auto";
  std::string name = "cuda";
  for (uint32_t i = 0; i < s.cuda_device_count; ++i) name += (i ? "," : ":") + std::to_string(s.cuda_devices[i]);
  return name;
}
void set_device(RenderSettings& s, const std::string& v) {
  auto bad = [&] {
    return SceneError("settings: device must be 'auto', 'cpu', 'cuda' or 'cuda:' with device numbers such as "
                      "'cuda:0,2', got '" + v + "'");
  };
  s.cuda_device_count = 0;
  if (v == "auto" || v == "cpu" || v == "cuda") {
    s.device = v == "auto" ? DeviceKind::kAuto : v == "cpu" ? DeviceKind::kCpu : DeviceKind::kCuda;
    return;
  }
  if (v.rfind("cuda:", 0) != 0) throw bad();
  std::vector<int32_t> list;
  size_t at = 5;
  while (at <= v.size()) {
    size_t comma = std::min(v.find(',', at), v.size());
    std::string number = v.substr(at, comma - at);
    if (number.empty() || number.size() > 3 || number.find_first_not_of("0123456789") != std::string::npos) throw bad();
    list.push_back(std::stoi(number));
    at = comma + 1;
  }
  if (list.size() > RenderSettings::kMaxDevices)
    throw SceneError("settings: device lists at most " + std::to_string(RenderSettings::kMaxDevices) +
                     " CUDA devices, got '" + v + "'");
  s.device = DeviceKind::kCuda;
  s.cuda_device_count = uint32_t(list.size());
  std::copy(list.begin(), list.end(), s.cuda_devices);
}

Material make_material(const std::string& name, const std::string& kind, py::handle base_color,
                       py::handle specular_color, py::handle emission, float ior, float roughness, float metallic,
                       float transmission, bool one_sided_emission, bool multiscatter, const py::dict& textures,
                       float normal_strength);

// A Material from the keyword arguments of Scene.add_material (for the probes).
Material make_material_from(const py::dict& d) {
  auto get = [&](const char* key, py::object fallback) { return d.contains(key) ? py::object(d[key]) : fallback; };
  py::tuple grey = py::make_tuple(0.8, 0.8, 0.8), white = py::make_tuple(1.0, 1.0, 1.0), black = py::make_tuple(0, 0, 0);
  return make_material(get("name", py::str("probe")).cast<std::string>(), get("kind", py::str("diffuse")).cast<std::string>(),
                       get("base_color", grey), get("specular_color", white), get("emission", black),
                       get("ior", py::float_(1.5)).cast<float>(), get("roughness", py::float_(0.0)).cast<float>(),
                       get("metallic", py::float_(0.0)).cast<float>(), get("transmission", py::float_(0.0)).cast<float>(),
                       false, get("multiscatter", py::bool_(true)).cast<bool>(), py::dict(), 1.0f);
}

// The settings the BSDF probes evaluate under.
RenderSettings probe_settings(const std::string& fresnel, bool multiscatter) {
  RenderSettings settings;
  settings.fresnel = fresnel_from(fresnel);
  settings.multiscatter_ggx = multiscatter;
  return settings;
}

py::dict bvh_dict(const BvhStatistics& s) {
  py::dict d;
  d["seconds"] = s.seconds;
  d["primitives"] = s.primitives;
  d["nodes"] = s.nodes;
  d["leaves"] = s.leaves;
  d["max_depth"] = s.max_depth;
  d["sah_cost"] = s.sah_cost;
  return d;
}

Material make_material(const std::string& name, const std::string& kind, py::handle base_color,
                       py::handle specular_color, py::handle emission, float ior, float roughness, float metallic,
                       float transmission, bool one_sided_emission, bool multiscatter, const py::dict& textures,
                       float normal_strength) {
  Material mat{};
  mat.kind = material_kind_from(kind);
  mat.base_color = to_vec3(base_color, "material '" + name + "': base_color");
  mat.specular_color = to_vec3(specular_color, "material '" + name + "': specular_color");
  mat.emission = to_vec3(emission, "material '" + name + "': emission");
  mat.ior = ior;
  mat.roughness = roughness;
  mat.metallic = metallic;
  mat.transmission = transmission;
  mat.flags = (one_sided_emission ? kMaterialOneSidedEmission : 0u) | (multiscatter ? 0u : kMaterialSingleScatter);
  mat.base_color_texture = mat.roughness_texture = mat.metallic_texture = mat.normal_texture = kNoTexture;
  mat.normal_strength = normal_strength;
  for (auto item : textures) {
    std::string slot = py::str(item.first);
    int32_t index = item.second.cast<int32_t>();
    if (slot == "base_color") mat.base_color_texture = index;
    else if (slot == "roughness") mat.roughness_texture = index;
    else if (slot == "metallic") mat.metallic_texture = index;
    else if (slot == "normal") mat.normal_texture = index;
    else throw SceneError("material '" + name + "': unknown texture slot '" + slot +
                          "' (expected base_color, roughness, metallic or normal)");
  }
  return mat;
}

#define MATERIAL_ARGS                                                                                      \
  py::arg("name"), py::arg("kind"), py::arg("base_color") = std::vector<double>{0.8, 0.8, 0.8},            \
      py::arg("specular_color") = std::vector<double>{1, 1, 1},                                            \
      py::arg("emission") = std::vector<double>{0, 0, 0}, py::arg("ior") = 1.5f, py::arg("roughness") = 0.0f, \
      py::arg("metallic") = 0.0f, py::arg("transmission") = 0.0f, py::arg("one_sided_emission") = false,     \
      py::arg("multiscatter") = true, py::arg("textures") = py::dict(), py::arg("normal_strength") = 1.0f

// World-space rays (origins float64 (N, 3), directions float32 (N, 3), tmax float32 (N,) or None for
// unbounded) as rays relative to the scene's render origin, the space the backends trace in.
std::vector<Ray> render_space_rays(Scene& scene, py::handle origins, py::handle directions, py::handle tmax,
                                   const std::string& what) {
  auto o = checked_array<double>(origins, what + ": origins", {-1, 3});
  py::ssize_t n = o.shape(0);
  auto d = checked_array<float>(directions, what + ": directions", {n, 3});
  py::array_t<float, py::array::c_style> tm;
  if (!tmax.is_none()) tm = checked_array<float>(tmax, what + ": tmax", {n});
  scene.prepare();
  glm::dvec3 origin = scene.render_origin();
  std::vector<Ray> rays(static_cast<size_t>(n));
  const double* op = o.data();
  const float* dp = d.data();
  for (py::ssize_t k = 0; k < n; ++k) {
    rays[k].origin = vec3(float(op[3 * k] - origin.x), float(op[3 * k + 1] - origin.y), float(op[3 * k + 2] - origin.z));
    rays[k].direction = vec3(dp[3 * k], dp[3 * k + 1], dp[3 * k + 2]);
    rays[k].tmax = tmax.is_none() ? kInfinity : tm.data()[k];
    rays[k].pad = 0.0f;
  }
  return rays;
}

py::array_t<float> rgba_array(std::vector<float>&& data, uint32_t w, uint32_t h) {
  auto* heap = new std::vector<float>(std::move(data));
  py::capsule owner(heap, [](void* p) { delete static_cast<std::vector<float>*>(p); });
  return py::array_t<float>({py::ssize_t(h), py::ssize_t(w), py::ssize_t(4)}, heap->data(), owner);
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
    } catch (const SceneError& e) {
      PyErr_SetString(g_scene_error, e.what());
    } catch (const DeviceError& e) {
      PyErr_SetString(g_device_error, e.what());
    }
  });

  m.def("cuda_compiled", &cuda_compiled, "Whether this build contains the CUDA backend.");
  m.def("cuda_devices", [] {
    py::list out;
    for (const CudaDeviceInfo& d : cuda_devices()) {
      py::dict e;
      e["index"] = d.index;
      e["name"] = d.name;
      e["compute_capability"] = std::to_string(d.compute_major) + "." + std::to_string(d.compute_minor);
      e["total_memory"] = d.total_memory;
      e["free_memory"] = d.free_memory;
      e["multiprocessors"] = d.multiprocessors;
      out.append(e);
    }
    return out;
  });
  m.def("cuda_status", [] {
    std::string why;
    bool ok = cuda_available(why);
    return py::make_tuple(ok, why);
  }, "(available, reason it is not)");

  m.def("cuda_trace_rays", [](Scene& scene, py::handle origins, py::handle directions, py::handle tmax, bool any_hit,
                              int repeats) {
    std::vector<Ray> rays = render_space_rays(scene, origins, directions, tmax, "cuda_trace_rays");
    py::ssize_t n = py::ssize_t(rays.size());
    std::vector<float> t;
    TraceTiming timing;
    {
      py::gil_scoped_release release;
      timing = cuda_trace_rays(scene, rays, any_hit, repeats, t);
    }
    py::array_t<float> t_out(n);
    std::copy(t.begin(), t.end(), t_out.mutable_data());
    return py::make_tuple(timing.seconds, timing.hits, t_out);
  }, py::arg("scene"), py::arg("origins"), py::arg("directions"), py::arg("tmax"), py::arg("any_hit") = false,
     py::arg("repeats") = 10,
     "Traversal micro-benchmark on CUDA device 0: (median seconds per launch, hits, t per ray).");

  py::class_<RenderSettings>(m, "RenderSettings", "Every speed/accuracy switch (see the README's table).")
      .def(py::init<>())
      .def_readwrite("width", &RenderSettings::width)
      .def_readwrite("height", &RenderSettings::height)
      .def_readwrite("samples", &RenderSettings::samples)
      .def_readwrite("max_depth", &RenderSettings::max_depth)
      .def_readwrite("max_diffuse_bounces", &RenderSettings::max_diffuse_bounces)
      .def_readwrite("max_glossy_bounces", &RenderSettings::max_glossy_bounces)
      .def_readwrite("max_transmission_bounces", &RenderSettings::max_transmission_bounces)
      .def_readwrite("seed", &RenderSettings::seed)
      .def_readwrite("anti_aliasing", &RenderSettings::anti_aliasing)
      .def_readwrite("depth_of_field", &RenderSettings::depth_of_field)
      .def_readwrite("russian_roulette", &RenderSettings::russian_roulette)
      .def_readwrite("rr_start_depth", &RenderSettings::rr_start_depth)
      .def_readwrite("rr_survival", &RenderSettings::rr_survival)
      .def_property("fresnel", [](const RenderSettings& s) { return fresnel_name(s.fresnel); },
                    [](RenderSettings& s, const std::string& v) { s.fresnel = fresnel_from(v); })
      .def_property("sampler", [](const RenderSettings& s) { return sampler_name(s.sampler); },
                    [](RenderSettings& s, const std::string& v) { s.sampler = sampler_from(v); })
      .def_readwrite("sample_clamp", &RenderSettings::sample_clamp)
      .def_readwrite("multiscatter_ggx", &RenderSettings::multiscatter_ggx)
      .def_readwrite("next_event_estimation", &RenderSettings::next_event_estimation)
      .def_readwrite("environment_sampling", &RenderSettings::environment_sampling)
      .def_readwrite("stream_compaction", &RenderSettings::stream_compaction)
      .def_readwrite("compaction_threshold", &RenderSettings::compaction_threshold)
      .def_readwrite("sort_by_material", &RenderSettings::sort_by_material)
      .def_readwrite("sort_window", &RenderSettings::sort_window)
      .def_readwrite("material_queues", &RenderSettings::material_queues)
      .def_readwrite("path_refill", &RenderSettings::path_refill)
      .def_readwrite("kernel_specialization", &RenderSettings::kernel_specialization)
      .def_readwrite("progressive", &RenderSettings::progressive)
      .def_readwrite("render_passes", &RenderSettings::render_passes)
      .def_readwrite("tile_size", &RenderSettings::tile_size)
      .def_readwrite("threads", &RenderSettings::threads)
      .def_property("device", &device_name, &set_device)
      .def("validate", &validate_settings);

  py::class_<Scene, std::shared_ptr<Scene>>(m, "Scene")
      .def(py::init<>())
      .def("add_mesh", [](Scene& s, const std::string& name, py::handle positions, py::handle indices,
                          py::handle normals, py::handle material_ids, py::handle uvs) {
             auto p = checked_array<float>(positions, "mesh '" + name + "': positions", {-1, 3});
             auto i = checked_array<int32_t>(indices, "mesh '" + name + "': indices", {-1, 3});
             py::ssize_t t = i.shape(0);
             py::array_t<float, py::array::c_style> n;
             py::array_t<int32_t, py::array::c_style> mid;
             if (!normals.is_none()) n = checked_array<float>(normals, "mesh '" + name + "': normals", {t, 3, 3});
             if (!material_ids.is_none())
               mid = checked_array<int32_t>(material_ids, "mesh '" + name + "': material_ids", {t});
             py::array_t<float, py::array::c_style> uv;
             if (!uvs.is_none()) uv = checked_array<float>(uvs, "mesh '" + name + "': uvs", {t, 3, 2});
             const float* np = normals.is_none() ? nullptr : n.data();
             const int32_t* mp = material_ids.is_none() ? nullptr : mid.data();
             const float* up = uvs.is_none() ? nullptr : uv.data();
             py::gil_scoped_release release;
             return s.add_mesh(name, p.data(), size_t(p.shape(0)), i.data(), size_t(t), np, mp, up);
           },
           py::arg("name"), py::arg("positions"), py::arg("indices"), py::arg("normals") = py::none(),
           py::arg("material_ids") = py::none(), py::arg("uvs") = py::none(),
           "Adds a triangle mesh (object space) and builds its BVH; returns its index.")
      .def("add_material", [](Scene& s, const std::string& name, const std::string& kind, py::handle base_color,
                              py::handle specular_color, py::handle emission, float ior, float roughness,
                              float metallic, float transmission, bool one_sided_emission, bool multiscatter,
                              py::dict textures, float normal_strength) {
             return s.add_material(name, make_material(name, kind, base_color, specular_color, emission, ior, roughness,
                                                       metallic, transmission, one_sided_emission, multiscatter,
                                                       textures, normal_strength));
           },
           MATERIAL_ARGS)
      .def("set_material", [](Scene& s, uint32_t index, const std::string& name, const std::string& kind,
                              py::handle base_color, py::handle specular_color, py::handle emission, float ior,
                              float roughness, float metallic, float transmission, bool one_sided_emission,
                              bool multiscatter, py::dict textures, float normal_strength) {
             s.set_material(index, make_material(name, kind, base_color, specular_color, emission, ior, roughness,
                                                 metallic, transmission, one_sided_emission, multiscatter, textures,
                                                 normal_strength));
           },
           py::arg("index"), MATERIAL_ARGS, "Replaces material `index` (geometry and BVHs are untouched).")
      .def("add_instance", [](Scene& s, const std::string& name, const std::string& shape, py::handle to_world,
                              const std::vector<uint32_t>& materials, uint32_t mesh) {
             Matrix4d m = to_matrix(to_world, "instance '" + name + "': to_world");
             return s.add_instance(name, shape_from(shape), mesh, m, materials);
           },
           py::arg("name"), py::arg("shape"), py::arg("to_world"), py::arg("materials"), py::arg("mesh") = 0)
      .def("set_instance_transform", [](Scene& s, uint32_t i, py::handle to_world) {
             s.set_instance_transform(i, to_matrix(to_world, "instance " + std::to_string(i) + ": to_world"));
           })
      .def("set_camera", [](Scene& s, py::handle to_world, const std::vector<float>& window, float lens_radius,
                            float focus_distance, float clip_near, float clip_far) {
             CameraData c;
             c.to_world = to_matrix(to_world, "camera: to_world");
             if (window.size() != 4) throw SceneError("camera: window must be (l, r, b, t)");
             for (int i = 0; i < 4; ++i) c.window[i] = window[i];
             c.lens_radius = lens_radius;
             c.focus_distance = focus_distance;
             c.clip_near = clip_near;
             c.clip_far = clip_far;
             s.set_camera(c);
           },
           py::arg("to_world"), py::arg("window"), py::arg("lens_radius") = 0.0f,
           py::arg("focus_distance") = 1.0f, py::arg("clip_near") = 0.0f, py::arg("clip_far") = 0.0f)
      .def("set_world", [](Scene& s, py::handle color, float strength, py::handle image, py::handle rotation) {
             WorldData w;
             w.color = to_vec3(color, "world: color");
             w.strength = strength;
             if (!image.is_none()) {
               auto img = checked_array<float>(image, "world: image", {-1, -1, 3});
               w.height = uint32_t(img.shape(0));
               w.width = uint32_t(img.shape(1));
               if (w.width == 0 || w.height == 0) throw SceneError("world: image is empty");
               w.pixels.resize(size_t(w.width) * w.height);
               const float* src = img.data();
               for (size_t i = 0; i < w.pixels.size(); ++i)
                 w.pixels[i] = vec4(src[3 * i], src[3 * i + 1], src[3 * i + 2], 1.0f);
             }
             if (!rotation.is_none()) {
               auto r = checked_array<double>(rotation, "world: rotation", {3, 3}).unchecked<2>();
               for (int row = 0; row < 3; ++row)
                 for (int col = 0; col < 3; ++col) w.rotation[col][row] = r(row, col);
             }
             s.set_world(w);
           },
           py::arg("color"), py::arg("strength") = 1.0f, py::arg("image") = py::none(),
           py::arg("rotation") = py::none())
      .def("add_light", [](Scene& s, const std::string& name, const std::string& kind, py::handle to_world,
                           py::handle power, float radius, bool soft_falloff, float spot_angle, float spot_blend,
                           float sun_angle, float size_x, float size_y, bool visible_camera) {
             LightData l;
             l.name = name;
             l.kind = light_kind_from(name, kind);
             l.to_world = to_matrix(to_world, "light '" + name + "': to_world");
             l.power = to_vec3(power, "light '" + name + "': power");
             l.radius = radius;
             l.soft_falloff = soft_falloff;
             l.spot_angle = spot_angle;
             l.spot_blend = spot_blend;
             l.sun_angle = sun_angle;
             l.size_x = size_x;
             l.size_y = size_y;
             l.visible_camera = visible_camera;
             return s.add_light(l);
           },
           py::arg("name"), py::arg("kind"), py::arg("to_world"), py::arg("power"), py::arg("radius") = 0.0f,
           py::arg("soft_falloff") = false, py::arg("spot_angle") = 0.0f, py::arg("spot_blend") = 0.0f,
           py::arg("sun_angle") = 0.0f, py::arg("size_x") = 0.0f, py::arg("size_y") = 0.0f,
           py::arg("visible_camera") = false,
           "Adds a lamp. power: colour x watts (sun: colour x irradiance W/m^2); angles in radians, sizes "
           "full lengths; the lamp shines down the -Z axis of to_world. A lamp with a size is found by BSDF "
           "rays too (it blocks nothing); camera rays see it only when visible_camera.")
      .def("add_texture", [](Scene& s, const std::string& name, py::handle image, const std::string& wrap) {
             TextureData t;
             t.name = name;
             auto img = checked_array<float>(image, "texture '" + name + "': image", {-1, -1, 4});
             t.height = uint32_t(img.shape(0));
             t.width = uint32_t(img.shape(1));
             const float* src = img.data();
             t.pixels.resize(size_t(t.width) * t.height);
             for (size_t i = 0; i < t.pixels.size(); ++i)
               t.pixels[i] = vec4(src[4 * i], src[4 * i + 1], src[4 * i + 2], src[4 * i + 3]);
             if (wrap == "repeat") t.wrap = TextureWrap::kRepeat;
             else if (wrap == "extend") t.wrap = TextureWrap::kExtend;
             else if (wrap == "clip") t.wrap = TextureWrap::kClip;
             else if (wrap == "mirror") t.wrap = TextureWrap::kMirror;
             else throw SceneError("texture '" + name + "': unknown wrap '" + wrap + "' (expected repeat, extend, clip or mirror)");
             return s.add_texture(std::move(t));
           },
           py::arg("name"), py::arg("image"), py::arg("wrap") = "repeat",
           "Adds an image texture: float32 (H, W, 4) linear RGBA, row 0 at the top; returns its index.")
      .def("used_textures", &Scene::used_textures, "Per texture: whether a material of some instance uses it "
           "(only those are uploaded to a device).")
      .def("clear_lights", &Scene::clear_lights, "Removes every lamp (emissive surfaces and the world stay).")
      .def("light_statistics", [](Scene& s) {
        s.prepare();
        static const char* names[kLightKindCount] = {"point", "spot", "sun", "rectangle", "ellipse",
                                                      "triangle", "shape", "environment"};
        py::dict counts;
        for (const char* n : names) counts[n] = 0;
        for (const Light& l : s.lights()) counts[names[uint32_t(l.kind)]] = counts[names[uint32_t(l.kind)]].cast<int>() + 1;
        py::dict d;
        d["count"] = s.lights().size();
        d["kinds"] = counts;
        return d;
      }, "The lights next-event estimation samples, by kind (emissive triangles and shapes included).")
      .def("features", [](const Scene& s) {
        SceneFeatures f = s.features();
        py::dict d;
        d["triangles"] = f.triangles;
        d["spheres"] = f.spheres;
        d["boxes"] = f.boxes;
        d["quads"] = f.quads;
        d["smooth_normals"] = f.smooth_normals;
        d["mirror"] = f.mirror;
        d["dielectric"] = f.dielectric;
        d["principled"] = f.principled;
        d["emission"] = f.emission;
        d["environment_map"] = f.environment_map;
        d["depth_of_field"] = f.depth_of_field;
        d["lamps"] = f.lamps;
        return d;
      })
      .def("bvh_statistics", [](Scene& s) {
        s.prepare();
        py::dict d;
        py::list meshes;
        for (const MeshData& mesh : s.meshes()) {
          py::dict e = bvh_dict(mesh.bvh);
          e["name"] = mesh.name;
          meshes.append(e);
        }
        d["meshes"] = meshes;
        d["top_level"] = bvh_dict(s.top_level_statistics());
        d["mesh_bvh_builds"] = s.build_counters().mesh_bvh_builds;
        d["top_level_builds"] = s.build_counters().top_level_builds;
        return d;
      }, "Build statistics of every mesh BVH and of the top level (rebuilt first if stale).")
      .def_property_readonly("instance_count", &Scene::instance_count)
      .def_property_readonly("render_origin", [](const Scene& s) {
        glm::dvec3 o = s.render_origin();
        return py::make_tuple(o.x, o.y, o.z);
      })
      .def("trace", [](Scene& s, py::handle origins, py::handle directions, bool any_hit) {
             // Batch ray queries in world space, for tests and benchmarks of traversal.
             std::vector<Ray> rays = render_space_rays(s, origins, directions, py::none(), "trace");
             const SceneView& view = s.prepare();
             py::ssize_t n = py::ssize_t(rays.size());
             py::array_t<float> t({n});
             py::array_t<int32_t> inst({n});
             auto tv = t.mutable_unchecked<1>();
             auto iv = inst.mutable_unchecked<1>();
             {
               py::gil_scoped_release release;
               for (py::ssize_t k = 0; k < n; ++k) {
                 Hit hit;
                 bool found = any_hit ? trace<true>(view, rays[k], hit) : trace<false>(view, rays[k], hit);
                 tv(k) = found ? hit.t : kInfinity;
                 iv(k) = found ? int32_t(hit.instance) : -1;
               }
             }
             // Report instances by the index add_instance returned, not their leaf slot.
             const std::vector<uint32_t>& order = s.instance_order();
             for (py::ssize_t k = 0; k < n; ++k)
               if (iv(k) >= 0) iv(k) = int32_t(order[size_t(iv(k))]);
             return py::make_tuple(t, inst);
           },
           py::arg("origins"), py::arg("directions"), py::arg("any_hit") = false,
           "Closest (or any) hit distance per ray and the hit instance (-1 for a miss).");

  py::class_<Renderer>(m, "Renderer")
      .def(py::init<>())
      .def("start", [](Renderer& r, std::shared_ptr<Scene> scene, const RenderSettings& settings) {
             py::gil_scoped_release release;
             r.start(std::move(scene), settings);
           }, py::arg("scene"), py::arg("settings"))
      .def("poll", [](Renderer& r, double timeout_s) {
             std::vector<TileUpdate> updates;
             {
               py::gil_scoped_release release;
               updates = r.poll(timeout_s);
             }
             py::list out;
             for (TileUpdate& u : updates)
               out.append(py::make_tuple(u.rect.x, u.rect.y, u.rect.w, u.rect.h,
                                         rgba_array(std::move(u.rgba), u.rect.w, u.rect.h), u.samples));
             return out;
           }, py::arg("timeout_s") = 0.1,
           "Finished passes/tiles since the last poll: (x, y, w, h, rgba (h, w, 4) float32, spp).")
      .def("cancel", &Renderer::cancel)
      .def("wait", &Renderer::wait, py::call_guard<py::gil_scoped_release>())
      .def_property_readonly("running", &Renderer::running)
      .def_property_readonly("message", &Renderer::message)
      .def("image", [](const Renderer& r) {
        std::vector<float> img = r.image();
        const RenderSettings& s = r.settings();
        if (img.empty()) return rgba_array({}, 0, 0);
        return rgba_array(std::move(img), s.width, s.height);
      })
      .def("passes", [](const Renderer& r) {
        // Cycles' pass names -> float32 (height, width, channels), row 0 at the top; empty without passes.
        std::vector<float> all = r.passes();
        const RenderSettings& s = r.settings();
        py::dict out;
        if (all.empty()) return out;
        uint32_t offset = 0;
        for (const auto& [name, channels] : kPassLayout) {
          py::array_t<float> a({py::ssize_t(s.height), py::ssize_t(s.width), py::ssize_t(channels)});
          float* dst = a.mutable_data();
          for (size_t p = 0; p < size_t(s.width) * s.height; ++p)
            for (uint32_t c = 0; c < channels; ++c) dst[p * channels + c] = all[p * kPassFloats + offset + c];
          out[name] = a;
          offset += channels;
        }
        return out;
      }, "The render passes beside Combined (Depth, Normal, Denoising Albedo, Denoising Normal), when "
         "settings.render_passes.")
      .def("statistics", [](const Renderer& r) {
        RenderStatistics s = r.statistics();
        py::dict d;
        d["device"] = s.device;
        d["samples_done"] = s.samples_done;
        d["samples_total"] = s.samples_total;
        d["progress"] = s.samples_total ? double(s.samples_done) / double(s.samples_total) : 0.0;
        d["segments"] = s.segments;
        d["dropped_samples"] = s.dropped_samples;
        d["passes_done"] = s.passes_done;
        d["seconds_prepare"] = s.seconds_prepare;
        d["seconds_upload"] = s.seconds_upload;
        d["seconds_render"] = s.seconds_render;
        d["seconds_first_update"] = s.seconds_first_update;
        d["elapsed"] = s.elapsed;
        double secs = s.elapsed > 0.0 ? s.elapsed : 1e-9;
        d["samples_per_second"] = double(s.samples_done) / secs;
        d["paths_per_second"] = double(s.samples_done) / secs;  // one camera path per sample
        d["segments_per_second"] = double(s.segments) / secs;
        py::dict stages;
        for (int k = 0; k < kStageCount; ++k) stages[kStageNames[k]] = s.stage_seconds[k];
        d["stage_seconds"] = stages;
        d["device_samples"] = s.device_samples;
        d["finished"] = s.finished;
        d["cancelled"] = s.cancelled;
        return d;
      });

  // Shared-code probes for unit tests: the same functions the backends call, one value at a time.
  py::module_ probes = m.def_submodule("probes", "Direct calls into core/include for tests");
  probes.def("intersect_triangle", [](std::vector<float> o, std::vector<float> d, std::vector<float> p0,
                                      std::vector<float> p1, std::vector<float> p2) -> py::object {
    TriangleHit h;
    if (!intersect_triangle(vec3(o[0], o[1], o[2]), vec3(d[0], d[1], d[2]), kInfinity, vec3(p0[0], p0[1], p0[2]),
                            vec3(p1[0], p1[1], p1[2]), vec3(p2[0], p2[1], p2[2]), h))
      return py::none();
    return py::make_tuple(h.t, h.b0, h.b1, h.b2);
  });
  probes.def("fresnel", [](float cos_i, float eta, const std::string& model) {
    return fresnel_dielectric(cos_i, eta, fresnel_from(model));
  });
  probes.def("scatter", [](const std::string& kind, std::vector<float> base, std::vector<float> spec, float ior,
                           std::vector<float> wo, std::vector<float> n, bool front_face, std::vector<float> u,
                           const std::string& fresnel) -> py::object {
    Material mat{};
    mat.kind = material_kind_from(kind);
    mat.base_color = vec3(base[0], base[1], base[2]);
    mat.specular_color = vec3(spec[0], spec[1], spec[2]);
    mat.ior = ior;
    RenderSettings settings;
    settings.fresnel = fresnel_from(fresnel);
    vec3 nn(n[0], n[1], n[2]);
    BsdfSample s = scatter(mat, vec3(wo[0], wo[1], wo[2]), nn, nn, front_face, vec3(u[0], u[1], u[2]), settings);
    if (!s.valid) return py::none();
    return py::make_tuple(py::make_tuple(s.direction.x, s.direction.y, s.direction.z),
                          py::make_tuple(s.weight.x, s.weight.y, s.weight.z), s.transmitted);
  });
  // The BSDF in a frame with normal +z (shading = geometric), over arrays: for the chi-square,
  // reciprocity and furnace tests. material: the keyword arguments of Scene.add_material.
  probes.def("bsdf_sample", [](py::dict material, std::vector<float> wo, py::handle u, bool front_face,
                               const std::string& fresnel, bool multiscatter) {
    Material mat = make_material_from(material);
    RenderSettings settings = probe_settings(fresnel, multiscatter);
    auto uu = checked_array<float>(u, "u", {-1, 3}).unchecked<2>();
    py::ssize_t n = uu.shape(0);
    py::array_t<float> dirs({n, py::ssize_t(3)}), weights({n, py::ssize_t(3)}), pdfs({n});
    py::array_t<int32_t> flags({n});  // 0 invalid, 1 sampled, 2 delta
    auto d = dirs.mutable_unchecked<2>();
    auto w = weights.mutable_unchecked<2>();
    auto p = pdfs.mutable_unchecked<1>();
    auto f = flags.mutable_unchecked<1>();
    vec3 normal(0.0f, 0.0f, 1.0f), o(wo[0], wo[1], wo[2]);
    for (py::ssize_t k = 0; k < n; ++k) {
      BsdfSample s = scatter(mat, o, normal, normal, front_face, vec3(uu(k, 0), uu(k, 1), uu(k, 2)), settings);
      for (int c = 0; c < 3; ++c) {
        d(k, c) = s.direction[c];
        w(k, c) = s.weight[c];
      }
      p(k) = s.pdf;
      f(k) = s.valid ? (s.delta ? 2 : 1) : 0;
    }
    return py::make_tuple(dirs, weights, pdfs, flags);
  }, py::arg("material"), py::arg("wo"), py::arg("u"), py::arg("front_face") = true, py::arg("fresnel") = "exact",
     py::arg("multiscatter") = true);
  probes.def("bsdf_eval", [](py::dict material, std::vector<float> wo, py::handle wi, bool front_face,
                             const std::string& fresnel, bool multiscatter) {
    Material mat = make_material_from(material);
    RenderSettings settings = probe_settings(fresnel, multiscatter);
    auto ww = checked_array<float>(wi, "wi", {-1, 3}).unchecked<2>();
    py::ssize_t n = ww.shape(0);
    py::array_t<float> values({n, py::ssize_t(3)}), pdfs({n});
    auto v = values.mutable_unchecked<2>();
    auto p = pdfs.mutable_unchecked<1>();
    vec3 normal(0.0f, 0.0f, 1.0f), o(wo[0], wo[1], wo[2]);
    for (py::ssize_t k = 0; k < n; ++k) {
      float pdf;
      vec3 f = eval_bsdf(mat, o, vec3(ww(k, 0), ww(k, 1), ww(k, 2)), normal, normal, front_face, settings, pdf);
      for (int c = 0; c < 3; ++c) v(k, c) = f[c];
      p(k) = pdf;
    }
    return py::make_tuple(values, pdfs);
  }, py::arg("material"), py::arg("wo"), py::arg("wi"), py::arg("front_face") = true, py::arg("fresnel") = "exact",
     py::arg("multiscatter") = true, "f |cos(wi)| of the non-delta lobes and the pdf of sampling wi.");
  // The multi-device split on stand-in devices (one CPU thread each, slowed down by the given factors).
  probes.def("render_on_fake_devices", [](std::shared_ptr<Scene> scene, const RenderSettings& settings,
                                          std::vector<double> slowdowns) {
    std::vector<std::unique_ptr<Backend>> devices;
    for (size_t i = 0; i < slowdowns.size(); ++i) devices.push_back(std::make_unique<FakeDevice>(int(i), slowdowns[i]));
    Renderer r;
    {
      py::gil_scoped_release release;
      r.start(scene, settings, std::make_unique<MultiBackend>(std::move(devices)));
      r.wait();
    }
    std::vector<float> rgba = r.image();
    py::array_t<float> image({py::ssize_t(settings.height), py::ssize_t(settings.width), py::ssize_t(4)});
    std::copy(rgba.begin(), rgba.end(), image.mutable_data());
    RenderStatistics s = r.statistics();
    return py::make_tuple(image, s.device, s.device_samples);
  }, py::arg("scene"), py::arg("settings"), py::arg("slowdowns"));
  probes.def("camera_rays", [](std::shared_ptr<Scene> scene, const RenderSettings& settings, uint32_t x,
                               uint32_t y, uint32_t samples) {
    const SceneView& view = scene->prepare();
    py::array_t<double> out({py::ssize_t(samples), py::ssize_t(2), py::ssize_t(3)});
    auto o = out.mutable_unchecked<3>();
    glm::dvec3 origin = scene->render_origin();
    for (uint32_t s = 0; s < samples; ++s) {
      PathRng rng = PathRng::make(x, y, s, settings.seed);
      Ray r = generate_camera_ray(view.camera, settings, x, y, rng);
      for (int k = 0; k < 3; ++k) {
        o(s, 0, k) = double(r.origin[k]) + origin[k];
        o(s, 1, k) = r.direction[k];
      }
    }
    return out;
  }, "World-space (origin, direction) of camera rays through pixel (x, y) for samples 0..n-1.");
  probes.def("rng_uniform", [](uint32_t x, uint32_t y, uint32_t sample, uint32_t seed, uint32_t bounce,
                               uint32_t dim, const std::string& sampler, uint32_t width) {
    return PathRng::make(x, y, sample, seed, sampler_from(sampler), width).uniform(bounce, dim);
  }, py::arg("x"), py::arg("y"), py::arg("sample"), py::arg("seed"), py::arg("bounce"), py::arg("dim"),
     py::arg("sampler") = "independent", py::arg("width") = 0);
}
