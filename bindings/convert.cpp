// The conversions of convert.h.
#include "convert.h"

#include <cudapt/closures.h>
#include <cudapt/shader/noise.h>
#include <cudapt/shader/pattern_nodes.h>
#include <cudapt/shader/voronoi.h>

#include <algorithm>

namespace cudapt::bindings {

Matrix4d to_matrix(const py::handle& obj, const std::string& what) {
  auto a = checked_array<double>(obj, what, {4, 4});
  auto r = a.unchecked<2>();
  Matrix4d m;
  for (int row = 0; row < 4; ++row)
    for (int col = 0; col < 4; ++col) m[col][row] = r(row, col);
  return m;
}

vec3 to_vec3(const py::handle& obj, const std::string& what) {
  std::vector<double> seq;
  try {
    seq = py::cast<std::vector<double>>(obj);
  } catch (const py::cast_error&) {
    throw SceneError(what + ": expected 3 numbers, got " + std::string(py::str(py::repr(obj))));
  }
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

Material make_material_from(const py::dict& d) {
  auto get = [&](const char* key, py::object fallback) { return d.contains(key) ? py::object(d[key]) : fallback; };
  py::tuple grey = py::make_tuple(0.8, 0.8, 0.8), white = py::make_tuple(1.0, 1.0, 1.0), black = py::make_tuple(0, 0, 0);
  Material mat = make_material(get("name", py::str("probe")).cast<std::string>(),
                               get("kind", py::str("diffuse")).cast<std::string>(), get("base_color", grey),
                               get("specular_color", white), get("emission", black),
                               get("ior", py::float_(1.5)).cast<float>(), get("roughness", py::float_(0.0)).cast<float>(),
                               get("metallic", py::float_(0.0)).cast<float>(),
                               get("transmission", py::float_(0.0)).cast<float>(), false,
                               get("multiscatter", py::bool_(true)).cast<bool>(), py::dict(), 1.0f);
  mat.aspect = principled_aspect(get("anisotropy", py::float_(0.0)).cast<float>());
  mat.thin_film.thickness = get("thin_film_thickness", py::float_(0.0)).cast<float>();
  mat.thin_film.ior = get("thin_film_ior", py::float_(1.33)).cast<float>();
  return mat;
}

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
    if (!is_finite(rays[k].direction) || !(glm::dot(rays[k].direction, rays[k].direction) > 0.0f) ||
        !is_finite(rays[k].origin))
      throw SceneError(what + ": ray " + std::to_string(k) + " has a zero or non-finite direction or origin");
    rays[k].tmax = tmax.is_none() ? kInfinity : tm.data()[k];
    rays[k].kind = kRayQuery;
  }
  return rays;
}

py::array_t<float> rgba_array(std::vector<float>&& data, uint32_t w, uint32_t h) {
  auto* heap = new std::vector<float>(std::move(data));
  py::capsule owner(heap, [](void* p) { delete static_cast<std::vector<float>*>(p); });
  return py::array_t<float>({py::ssize_t(h), py::ssize_t(w), py::ssize_t(4)}, heap->data(), owner);
}

ShaderProgram to_program(const py::handle& program, const std::string& what) {
  ShaderProgram p;
  if (program.is_none()) return p;
  py::tuple t = py::reinterpret_borrow<py::object>(program).cast<py::tuple>();
  if (t.size() != 2) throw SceneError(what + ": expected (code, constants)");
  auto code = checked_array<uint32_t>(t[0], what + " code", {-1});
  auto constants = checked_array<float>(t[1], what + " constants", {-1, 4});
  p.code.assign(code.data(), code.data() + code.size());
  p.constants.resize(size_t(constants.shape(0)));
  for (size_t i = 0; i < p.constants.size(); ++i)
    p.constants[i] = vec4(constants.at(i, 0), constants.at(i, 1), constants.at(i, 2), constants.at(i, 3));
  return p;
}

py::dict shader_tables() {
  py::dict ops;
#define CUDAPT_OP_ENTRY(e, name, in, out) ops[name] = py::make_tuple(uint32_t(ShaderOp::e), in, out);
  CUDAPT_SHADER_OPS(CUDAPT_OP_ENTRY)
#undef CUDAPT_OP_ENTRY
  py::dict tables;
  tables["ops"] = ops;
  auto modes = [](std::initializer_list<const char*> names) {
    py::dict d;
    uint32_t i = 0;
    for (const char* n : names) d[n] = i++;
    return d;
  };
#define CUDAPT_MODE_NAME(e, name) name,
  tables["math"] = modes({CUDAPT_MATH_MODES(CUDAPT_MODE_NAME)});
  tables["vector_math"] = modes({CUDAPT_VECTOR_MATH_MODES(CUDAPT_MODE_NAME)});
  tables["blend"] = modes({CUDAPT_BLEND_MODES(CUDAPT_MODE_NAME)});
  tables["map_range"] = modes({CUDAPT_MAP_RANGE_MODES(CUDAPT_MODE_NAME)});
  tables["clamp"] = modes({CUDAPT_CLAMP_MODES(CUDAPT_MODE_NAME)});
  tables["color"] = modes({CUDAPT_COLOR_MODES(CUDAPT_MODE_NAME)});
  tables["gradient"] = modes({CUDAPT_GRADIENT_MODES(CUDAPT_MODE_NAME)});
  tables["mapping"] = modes({CUDAPT_MAPPING_MODES(CUDAPT_MODE_NAME)});
  tables["normal_map"] = modes({CUDAPT_NORMAL_MAP_MODES(CUDAPT_MODE_NAME)});
  tables["tangent"] = modes({CUDAPT_TANGENT_MODES(CUDAPT_MODE_NAME)});
  tables["projection"] = modes({CUDAPT_PROJECTION_MODES(CUDAPT_MODE_NAME)});
  tables["image_projection"] = modes({CUDAPT_IMAGE_PROJECTIONS(CUDAPT_MODE_NAME)});
  tables["vector_rotate"] = modes({CUDAPT_ROTATE_MODES(CUDAPT_MODE_NAME)});
  tables["rotate_direction"] = modes({CUDAPT_ROTATE_DIRECTIONS(CUDAPT_MODE_NAME)});
  tables["bump_point"] = modes({CUDAPT_BUMP_POINTS(CUDAPT_MODE_NAME)});
  tables["vector_transform"] = modes({CUDAPT_TRANSFORM_TYPES(CUDAPT_MODE_NAME)});
  tables["subsurface"] = modes({CUDAPT_SUBSURFACE_METHODS(CUDAPT_MODE_NAME)});
  py::dict spaces;  // "FROM/TO" -> the variant word
  uint32_t from = 0;
  for (const char* a : {CUDAPT_TRANSFORM_SPACES(CUDAPT_MODE_NAME)}) {
    uint32_t to = 0;
    for (const char* b : {CUDAPT_TRANSFORM_SPACES(CUDAPT_MODE_NAME)})
      spaces[py::str(std::string(a) + "/" + b)] = from * uint32_t(TransformSpace::kCount) + to++;
    ++from;
  }
  tables["transform_spaces"] = spaces;
  tables["bump"] = modes({CUDAPT_BUMP_MODES(CUDAPT_MODE_NAME)});
  tables["noise_dimensions"] = modes({CUDAPT_NOISE_DIMENSIONS(CUDAPT_MODE_NAME)});
  tables["noise_type"] = modes({CUDAPT_NOISE_TYPES(CUDAPT_MODE_NAME)});
  tables["wave"] = modes({CUDAPT_WAVE_TYPES(CUDAPT_MODE_NAME)});
  tables["wave_profile"] = modes({CUDAPT_WAVE_PROFILES(CUDAPT_MODE_NAME)});
  py::dict depths;  // the Magic texture's turbulence depth, by its number
  for (uint32_t d = 0; d <= kMagicMaxDepth; ++d) depths[py::str(std::to_string(d))] = d;
  tables["magic_depth"] = depths;
  py::dict voronoi;  // "FEATURE/METRIC" -> the variant word
  uint32_t feature = 0;
  for (const char* f : {CUDAPT_VORONOI_FEATURES(CUDAPT_MODE_NAME)}) {
    uint32_t metric = 0;
    for (const char* m : {CUDAPT_VORONOI_METRICS(CUDAPT_MODE_NAME)})
      voronoi[py::str(std::string(f) + "/" + m)] = voronoi_variant(VoronoiFeature(feature), VoronoiMetric(metric++));
    ++feature;
  }
  tables["voronoi"] = voronoi;
#undef CUDAPT_MODE_NAME
  py::dict flags;
  flags["clamp_factor"] = uint32_t(kFlagClampFactor);
  flags["clamp_result"] = uint32_t(kFlagClampResult);
  flags["non_uniform"] = uint32_t(kFlagNonUniform);
  flags["closest"] = uint32_t(kFlagClosest);
  flags["interpolate"] = uint32_t(kFlagInterpolate);
  flags["multiscatter"] = uint32_t(kFlagMultiscatter);
  flags["extrapolate"] = uint32_t(kFlagExtrapolate);
  flags["normalize"] = uint32_t(kFlagNormalize);
  tables["flags"] = flags;
  tables["registers"] = kShaderRegisters;
  tables["constant"] = kOperandConstant;
  tables["none"] = kOperandNone;
  tables["max_closures"] = kMaxClosures;
  return tables;
}

}  // namespace cudapt::bindings
