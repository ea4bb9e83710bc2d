#include "scene.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "alias_table.h"
#include "errors.h"
#include "world_program.h"

namespace cudapt {
namespace {

std::string format_vec(const float* v, int n) {
  std::ostringstream s;
  s << "(";
  for (int i = 0; i < n; ++i) s << (i ? ", " : "") << v[i];
  s << ")";
  return s.str();
}

bool finite3(const float* v) { return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]); }

Affine3 to_affine(const Matrix4d& m) {
  Affine3 a;
  for (int r = 0; r < 3; ++r) a.rows[r] = vec4(float(m[0][r]), float(m[1][r]), float(m[2][r]), float(m[3][r]));
  return a;
}

Aabb unit_shape_bounds(ShapeKind shape) {
  Aabb b;
  b.min = vec3(-0.5f, -0.5f, shape == ShapeKind::kQuad ? 0.0f : -0.5f);
  b.max = vec3(0.5f, 0.5f, shape == ShapeKind::kQuad ? 0.0f : 0.5f);
  return b;
}

// m with the flags its program decides (the caller's are ignored).
Material with_program_flags(Material m, const ShaderProgram& program) {
  m.flags &= ~uint32_t(kMaterialSeeThrough);
  if (program_is_see_through(program)) m.flags |= kMaterialSeeThrough;
  return m;
}

}  // namespace

void Scene::check_not_rendering(const char* what) const {
  if (users_.load() > 0)
    throw SceneError(std::string("cannot ") + what + " while the scene is being rendered");
}

void Scene::check_transform(const std::string& name, const Matrix4d& m) const {
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r)
      if (!std::isfinite(m[c][r])) {
        std::ostringstream s;
        s << "instance '" << name << "': transform element [" << r << "][" << c << "] is not finite ("
          << m[c][r] << ")";
        throw SceneError(s.str());
      }
  // Instances are kept in float32 on the devices: the transform and its inverse must fit.
  const double float_max = 3.0e38;
  double det = glm::determinant(glm::dmat3(m));
  if (!(std::abs(det) > 1e-300) || !std::isfinite(det))
    throw SceneError("instance '" + name + "': transform is singular or overflows (determinant " +
                     std::to_string(det) + ")");
  Matrix4d inv = glm::inverse(m);
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r)
      if (!(std::abs(m[c][r]) < float_max) || !(std::abs(inv[c][r]) < float_max))
        throw SceneError("instance '" + name + "': transform element [" + std::to_string(r) + "][" +
                         std::to_string(c) + "] (or its inverse) is out of float range");
}

uint32_t Scene::add_mesh(const std::string& name, const float* positions, size_t vertex_count,
                         const int32_t* indices, size_t triangle_count, const float* corner_normals,
                         const int32_t* material_ids, const float* corner_uvs, const float* texspace) {
  check_not_rendering("add a mesh");
  if (triangle_count == 0) throw SceneError("mesh '" + name + "': has no triangles");
  if (triangle_count >= (1u << 31) || vertex_count >= (1u << 31))
    throw SceneError("mesh '" + name + "': too many triangles or vertices for 32-bit indices");
  for (size_t v = 0; v < vertex_count; ++v)
    if (!finite3(positions + 3 * v))
      throw SceneError("mesh '" + name + "': vertex " + std::to_string(v) + " is not finite " +
                       format_vec(positions + 3 * v, 3));
  MeshData mesh;
  mesh.name = name;
  mesh.smooth = corner_normals != nullptr;
  for (size_t t = 0; t < triangle_count; ++t) {
    for (int k = 0; k < 3; ++k) {
      int32_t i = indices[3 * t + k];
      if (i < 0 || size_t(i) >= vertex_count)
        throw SceneError("mesh '" + name + "': triangle " + std::to_string(t) + " refers to vertex " +
                         std::to_string(i) + " but the mesh has " + std::to_string(vertex_count) +
                         " vertices");
      const float* p = positions + 3 * size_t(i);
      mesh.bounds.grow(vec3(p[0], p[1], p[2]));
      if (corner_uvs && !(std::isfinite(corner_uvs[6 * t + 2 * k]) && std::isfinite(corner_uvs[6 * t + 2 * k + 1])))
        throw SceneError("mesh '" + name + "': UV of triangle " + std::to_string(t) + " corner " + std::to_string(k) +
                         " is not finite " + format_vec(corner_uvs + 6 * t + 2 * k, 2));
      if (corner_normals && !finite3(corner_normals + 9 * t + 3 * k))
        throw SceneError("mesh '" + name + "': normal of triangle " + std::to_string(t) + " corner " +
                         std::to_string(k) + " is not finite " + format_vec(corner_normals + 9 * t + 3 * k, 3));
    }
    if (material_ids) {
      if (material_ids[t] < 0)
        throw SceneError("mesh '" + name + "': triangle " + std::to_string(t) + " has material id " +
                         std::to_string(material_ids[t]) + " (must be >= 0)");
      mesh.slot_count = std::max(mesh.slot_count, uint32_t(material_ids[t]) + 1);
    }
  }
  if (texspace) {
    if (!finite3(texspace) || !finite3(texspace + 3))
      throw SceneError("mesh '" + name + "': texture space is not finite " + format_vec(texspace, 6));
    mesh.texspace_low = vec3(texspace[0], texspace[1], texspace[2]);
    mesh.texspace_extent = vec3(texspace[3], texspace[4], texspace[5]);
  } else {  // Blender's automatic texture space: the bounds, a flat axis given the extent 2
    vec3 centre = 0.5f * (mesh.bounds.min + mesh.bounds.max), half = 0.5f * (mesh.bounds.max - mesh.bounds.min);
    for (int a = 0; a < 3; ++a) half[a] = half[a] == 0.0f ? 1.0f : glm::max(half[a], 1e-5f);
    mesh.texspace_low = centre - half;
    mesh.texspace_extent = 2.0f * half;
  }
  for (int a = 0; a < 3; ++a)
    if (mesh.texspace_extent[a] == 0.0f) mesh.texspace_extent[a] = 1.0f;  // a flat given space stays finite
  // In the caller's order; prepare() builds the shared BVH (and puts the triangles in its order) where a
  // render traces it.
  mesh.triangle_index.resize(triangle_count);
  for (size_t t = 0; t < triangle_count; ++t) mesh.triangle_index[t] = uint32_t(t);
  mesh.vertices.resize(3 * triangle_count);
  mesh.slots.resize(triangle_count);
  if (mesh.smooth) mesh.normals.resize(3 * triangle_count);
  if (corner_uvs) mesh.uvs.resize(3 * triangle_count);
  for (size_t t = 0; t < triangle_count; ++t) {
    for (int k = 0; k < 3; ++k) {
      const float* p = positions + 3 * size_t(indices[3 * t + k]);
      mesh.vertices[3 * t + k] = vec3(p[0], p[1], p[2]);
      if (mesh.smooth) {
        const float* n = corner_normals + 9 * t + 3 * k;
        mesh.normals[3 * t + k] = vec3(n[0], n[1], n[2]);
      }
      if (corner_uvs) mesh.uvs[3 * t + k] = vec2(corner_uvs[6 * t + 2 * k], corner_uvs[6 * t + 2 * k + 1]);
    }
    mesh.slots[t] = material_ids ? uint32_t(material_ids[t]) : 0;
  }
  meshes_.push_back(std::move(mesh));
  return uint32_t(meshes_.size() - 1);
}

namespace {

// v's groups of `per` entries, group j becoming group order[j].
template <typename T>
void permute(std::vector<T>& v, const std::vector<uint32_t>& order, size_t per) {
  if (v.empty()) return;
  std::vector<T> out(v.size());
  for (size_t j = 0; j < order.size(); ++j)
    for (size_t k = 0; k < per; ++k) out[per * j + k] = v[per * size_t(order[j]) + k];
  v = std::move(out);
}

}  // namespace

void Scene::build_shared_bvh(MeshData& mesh) {
  size_t triangles = mesh.slots.size();
  std::vector<Aabb> boxes(triangles);
  for (size_t t = 0; t < triangles; ++t)
    for (int k = 0; k < 3; ++k) boxes[t].grow(mesh.vertices[3 * t + k]);
  BvhBuild bvh = build_bvh(boxes);
  // Each leaf's triangles contiguous: every per-triangle array in the BVH's order.
  permute(mesh.vertices, bvh.order, 3);
  permute(mesh.normals, bvh.order, 3);
  permute(mesh.uvs, bvh.order, 3);
  permute(mesh.slots, bvh.order, 1);
  permute(mesh.triangle_index, bvh.order, 1);
  for (auto& attribute : mesh.attributes) permute(attribute.second, bvh.order, 3);
  mesh.nodes = std::move(bvh.nodes);
  mesh.bvh = bvh.statistics;
  mesh.host_bvh.reset();  // its triangle numbers were the old order's
  counters_.mesh_bvh_builds++;
}

const HostBvh* Scene::host_bvh(uint32_t i) const {
  std::lock_guard<std::mutex> lock(host_bvh_mutex_);
  const MeshData& mesh = meshes_.at(i);
  if (!mesh.host_bvh && host_bvh_available()) {
    mesh.host_bvh = build_host_bvh(mesh.vertices);
    counters_.host_bvh_builds++;
  }
  return mesh.host_bvh.get();
}

uint32_t Scene::add_material(const std::string& name, const Material& m, ShaderProgram program) {
  check_not_rendering("add a material");
  validate_material(name, m);
  validate_program("material '" + name + "': program", program, textures_.size());
  materials_.push_back(with_program_flags(m, program));
  programs_.push_back(std::move(program));
  programs_dirty_ = true;
  material_names_.push_back(name);
  return uint32_t(materials_.size() - 1);
}

void Scene::set_material(uint32_t index, const Material& m, ShaderProgram program) {
  check_not_rendering("change a material");
  if (index >= materials_.size()) throw SceneError("material index " + std::to_string(index) + " out of range");
  validate_material(material_names_[index], m);
  validate_program("material '" + material_names_[index] + "': program", program, textures_.size());
  materials_[index] = with_program_flags(m, program);
  programs_[index] = std::move(program);
  programs_dirty_ = true;
}

void Scene::add_mesh_attribute(uint32_t index, uint32_t id, const float* corners) {
  check_not_rendering("add a mesh attribute");
  if (index >= meshes_.size()) throw SceneError("mesh index " + std::to_string(index) + " out of range");
  MeshData& mesh = meshes_[index];
  const size_t triangles = mesh.triangle_index.size();
  for (size_t i = 0; i < 12 * triangles; ++i)
    if (!std::isfinite(corners[i]))
      throw SceneError("mesh '" + mesh.name + "': attribute " + std::to_string(id) + " of triangle " +
                       std::to_string(i / 12) + " is not finite");
  std::vector<vec4> data(3 * triangles);
  for (size_t j = 0; j < triangles; ++j)
    for (int k = 0; k < 3; ++k) {
      const float* c = corners + 12 * size_t(mesh.triangle_index[j]) + 4 * k;
      data[3 * j + k] = vec4(c[0], c[1], c[2], c[3]);
    }
  for (auto& a : mesh.attributes)
    if (a.first == id) {
      a.second = std::move(data);
      return;
    }
  mesh.attributes.emplace_back(id, std::move(data));
}

uint32_t Scene::add_texture(TextureData texture) {
  check_not_rendering("add a texture");
  const std::string where = "texture '" + texture.name + "': ";
  if (texture.width == 0 || texture.height == 0) throw SceneError(where + "image is empty");
  if (texture.pixels.size() != size_t(texture.width) * texture.height)
    throw SceneError(where + "has " + std::to_string(texture.pixels.size()) + " pixels, expected " +
                     std::to_string(size_t(texture.width) * texture.height));
  if (uint32_t(texture.wrap) > uint32_t(TextureWrap::kMirror)) throw SceneError(where + "unknown wrap mode");
  for (vec4& p : texture.pixels)
    for (int c = 0; c < 4; ++c)
      if (!std::isfinite(p[c])) p[c] = 0.0f;  // the loaders warn first
  textures_.push_back(std::move(texture));
  return uint32_t(textures_.size() - 1);
}

std::vector<bool> Scene::used_materials() const {
  std::vector<bool> used(materials_.size(), false);
  for (const InstanceData& inst : instances_)
    for (uint32_t i : inst.materials) used[i] = true;
  return used;
}

std::vector<bool> Scene::used_textures() const {
  std::vector<bool> material_used = used_materials(), used(textures_.size(), false);
  for (size_t i = 0; i < materials_.size(); ++i) {
    if (!material_used[i]) continue;  // each used material's textures once, however many instances share it
    for (int32_t t : {materials_[i].base_color_texture, materials_[i].roughness_texture, materials_[i].metallic_texture,
                      materials_[i].normal_texture})
      if (t >= 0) used[size_t(t)] = true;
    for (uint32_t t : program_textures(programs_[i])) used[t] = true;
  }
  return used;
}

void Scene::validate_material(const std::string& name, const Material& m) const {
  auto check_color = [&](const char* field, vec3 c) {
    if (!is_finite(c) || c.x < 0.0f || c.y < 0.0f || c.z < 0.0f)
      throw SceneError("material '" + name + "': " + field + " must be finite and >= 0, got " +
                       format_vec(&c.x, 3));
  };
  check_color("base_color", m.base_color);
  check_color("specular_color", m.specular_color);
  check_color("emission", m.emission);
  if (!(m.ior > 0.0f) || !std::isfinite(m.ior))
    throw SceneError("material '" + name + "': ior must be a finite number > 0, got " + std::to_string(m.ior));
  auto check_unit = [&](const char* field, float v) {
    if (!(v >= 0.0f && v <= 1.0f))
      throw SceneError("material '" + name + "': " + field + " must be in [0, 1], got " + std::to_string(v));
  };
  check_unit("roughness", m.roughness);
  check_unit("metallic", m.metallic);
  check_unit("transmission", m.transmission);
  if (!(m.normal_strength >= 0.0f) || !std::isfinite(m.normal_strength))
    throw SceneError("material '" + name + "': normal_strength must be finite and >= 0, got " +
                     std::to_string(m.normal_strength));
  for (int32_t t : {m.base_color_texture, m.roughness_texture, m.metallic_texture, m.normal_texture})
    if (t != kNoTexture && (t < 0 || size_t(t) >= textures_.size()))
      throw SceneError("material '" + name + "': texture index " + std::to_string(t) + " out of range (" +
                       std::to_string(textures_.size()) + " textures)");
  if (uint32_t(m.kind) >= kMaterialKindCount)
    throw SceneError("material '" + name + "': unknown kind " + std::to_string(uint32_t(m.kind)));
}

uint32_t Scene::add_instance(const std::string& name, ShapeKind shape, uint32_t mesh, const Matrix4d& to_world,
                             const std::vector<uint32_t>& materials, uint32_t visibility, const InstanceInfo& info) {
  check_not_rendering("add an instance");
  if (uint32_t(shape) >= kShapeKindCount) throw SceneError("instance '" + name + "': unknown shape");
  if (shape == ShapeKind::kMesh && mesh >= meshes_.size())
    throw SceneError("instance '" + name + "': mesh index " + std::to_string(mesh) + " out of range (" +
                     std::to_string(meshes_.size()) + " meshes)");
  if (materials.empty()) throw SceneError("instance '" + name + "': needs at least one material");
  for (uint32_t m : materials)
    if (m >= materials_.size())
      throw SceneError("instance '" + name + "': material index " + std::to_string(m) + " out of range (" +
                       std::to_string(materials_.size()) + " materials)");
  if (shape == ShapeKind::kMesh && meshes_[mesh].slot_count > materials.size())
    throw SceneError("instance '" + name + "': mesh '" + meshes_[mesh].name + "' uses " +
                     std::to_string(meshes_[mesh].slot_count) + " material slots but " +
                     std::to_string(materials.size()) + " materials were given");
  check_transform(name, to_world);
  if (visibility & ~kVisibleToAll) throw SceneError("instance '" + name + "': unknown ray kinds in its visibility");
  if (!is_finite(vec3(info.color)) || !std::isfinite(info.color.w) || !std::isfinite(info.random) ||
      !std::isfinite(info.pass_index))
    throw SceneError("instance '" + name + "': colour, random and pass index must be finite");
  instances_.push_back(
      InstanceData{name, shape, shape == ShapeKind::kMesh ? mesh : 0, to_world, materials, visibility, info});
  top_level_dirty_ = true;
  return uint32_t(instances_.size() - 1);
}

void Scene::set_instance_transform(uint32_t instance, const Matrix4d& to_world) {
  check_not_rendering("move an instance");
  if (instance >= instances_.size())
    throw SceneError("instance index " + std::to_string(instance) + " out of range");
  check_transform(instances_[instance].name, to_world);
  instances_[instance].to_world = to_world;
  top_level_dirty_ = true;
}

void Scene::set_camera(const CameraData& camera) {
  check_not_rendering("change the camera");
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r)
      if (!std::isfinite(camera.to_world[c][r])) throw SceneError("camera: transform is not finite");
  if (!(camera.window[1] > camera.window[0]) || !(camera.window[3] > camera.window[2]) ||
      !std::isfinite(camera.window[1] - camera.window[0]) || !std::isfinite(camera.window[3] - camera.window[2]))
    throw SceneError("camera: window " + format_vec(camera.window, 4) + " must have l < r and b < t");
  if (!(camera.lens_radius >= 0.0f) || !std::isfinite(camera.lens_radius))
    throw SceneError("camera: lens_radius must be >= 0, got " + std::to_string(camera.lens_radius));
  if (!(camera.focus_distance > 0.0f) || !std::isfinite(camera.focus_distance))
    throw SceneError("camera: focus_distance must be > 0, got " + std::to_string(camera.focus_distance));
  if (!(camera.clip_near >= 0.0f) || !(camera.clip_far >= 0.0f))
    throw SceneError("camera: clip distances must be >= 0");
  glm::dvec3 old_origin(camera_.to_world[3]);
  camera_ = camera;
  if (glm::dvec3(camera_.to_world[3]) != old_origin) top_level_dirty_ = true;  // new render origin
}

void Scene::set_world(const WorldData& world) {
  check_not_rendering("change the world");
  if (!is_finite(world.color) || world.color.x < 0.0f || world.color.y < 0.0f || world.color.z < 0.0f)
    throw SceneError("world: color must be finite and >= 0, got " + format_vec(&world.color.x, 3));
  if (!(world.strength >= 0.0f) || !std::isfinite(world.strength))
    throw SceneError("world: strength must be finite and >= 0, got " + std::to_string(world.strength));
  if (world.pixels.size() != size_t(world.width) * world.height)
    throw SceneError("world: image has " + std::to_string(world.pixels.size()) + " pixels, expected " +
                     std::to_string(size_t(world.width) * world.height));
  world_ = world;
  // Non-finite or negative texels cannot be rendered; they become black (the loaders warn first).
  for (vec4& p : world_.pixels)
    for (int c = 0; c < 4; ++c)
      if (!std::isfinite(p[c]) || p[c] < 0.0f) p[c] = 0.0f;
  environment_distribution_ = build_environment_distribution(world_.pixels, world_.width, world_.height);
}

void Scene::set_world_program(const ShaderProgram& program, uint32_t width, uint32_t height) {
  check_not_rendering("change the world");
  validate_program("world: program", program, textures_.size());
  if (width == 0 || height == 0 || size_t(width) * height > (size_t(1) << 26))
    throw SceneError("world: bake size " + std::to_string(width) + "x" + std::to_string(height) +
                     " must be non-zero and at most 2^26 texels");
  std::vector<TextureView> views;
  // Images wrap around the world in longitude and stop at the poles.
  for (const TextureData& t : textures_)
    views.push_back(TextureView{t.pixels.data(), 0, t.width, t.height, TextureWrap::kRepeat, TextureWrap::kExtend});
  WorldData w;
  w.pixels = bake_world(program, views, width, height);
  w.width = width;
  w.height = height;
  set_world(w);
}

void Scene::clear_lights() {
  check_not_rendering("remove lights");
  lamps_.clear();
}

uint32_t Scene::add_light(const LightData& light) {
  check_not_rendering("add a light");
  const std::string where = "light '" + light.name + "': ";
  if (light.kind != LightKind::kPoint && light.kind != LightKind::kSpot && light.kind != LightKind::kSun &&
      light.kind != LightKind::kRectangle && light.kind != LightKind::kEllipse)
    throw SceneError(where + "unknown kind " + std::to_string(uint32_t(light.kind)));
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r)
      if (!std::isfinite(light.to_world[c][r])) throw SceneError(where + "transform is not finite");
  if (!is_finite(light.power) || light.power.x < 0.0f || light.power.y < 0.0f || light.power.z < 0.0f)
    throw SceneError(where + "power must be finite and >= 0, got " + format_vec(&light.power.x, 3));
  auto check = [&](const char* field, float v, float hi) {
    if (!(v >= 0.0f) || !(v <= hi))
      throw SceneError(where + field + " must be in [0, " + std::to_string(hi) + "], got " + std::to_string(v));
  };
  check("radius", light.radius, 3e38f);
  check("spot_angle", light.spot_angle, float(M_PI));
  check("spot_blend", light.spot_blend, 1.0f);
  check("sun_angle", light.sun_angle, float(M_PI));
  check("size_x", light.size_x, 3e38f);
  check("size_y", light.size_y, 3e38f);
  lamps_.push_back(light);
  return uint32_t(lamps_.size() - 1);
}

const SceneView& Scene::prepare(uint32_t shared_below) {
  auto unbuilt = [&](const MeshData& mesh) { return mesh.nodes.empty() && mesh.slots.size() < shared_below; };
  if (users_.load() > 0) {  // the scene cannot have changed: every edit is refused meanwhile
    if (std::any_of(meshes_.begin(), meshes_.end(), unbuilt))
      throw SceneError("scene: this render traces the meshes' shared BVHs, which cannot be built while another "
                       "render uses the scene");
    return view_;
  }
  for (MeshData& mesh : meshes_)
    if (unbuilt(mesh)) build_shared_bvh(mesh);
  if (top_level_dirty_) {
    origin_ = glm::dvec3(camera_.to_world[3]);
    std::vector<Aabb> boxes(instances_.size());
    std::vector<InstanceView> views(instances_.size());
    std::vector<std::vector<uint32_t>> slot_lists(instances_.size());
    for (size_t i = 0; i < instances_.size(); ++i) {
      const InstanceData& inst = instances_[i];
      // Subtract the render origin in double before rounding to float: far scenes stay precise.
      Matrix4d to_render = inst.to_world;
      to_render[3] -= glm::dvec4(origin_, 0.0);
      Matrix4d to_object = glm::inverse(to_render);
      InstanceView& v = views[i];
      v.to_render = to_affine(to_render);
      v.to_object = to_affine(to_object);
      v.shape = inst.shape;
      v.mesh = inst.mesh;
      v.material_count = uint32_t(inst.materials.size());
      v.visibility = inst.visibility;
      Aabb local = inst.shape == ShapeKind::kMesh ? meshes_[inst.mesh].bounds : unit_shape_bounds(inst.shape);
      for (int c = 0; c < 8; ++c) {
        glm::dvec4 corner((c & 1) ? local.max.x : local.min.x, (c & 2) ? local.max.y : local.min.y,
                          (c & 4) ? local.max.z : local.min.z, 1.0);
        glm::dvec4 w = to_render * corner;
        // Round outward so that float rounding cannot shrink the box below the true bounds.
        vec3 wf(w);
        boxes[i].grow(vec3(next_float_down(wf.x), next_float_down(wf.y), next_float_down(wf.z)));
        boxes[i].grow(vec3(next_float_up(wf.x), next_float_up(wf.y), next_float_up(wf.z)));
      }
    }
    instance_views_.clear();
    instance_info_.clear();
    slot_table_.clear();
    tlas_nodes_.clear();
    instance_order_.clear();
    if (!instances_.empty()) {
      BvhBuild tlas = build_bvh(boxes);
      tlas_stats_ = tlas.statistics;
      tlas_nodes_ = std::move(tlas.nodes);
      instance_order_ = tlas.order;
      for (uint32_t i : tlas.order) {
        InstanceView v = views[i];
        v.material_base = uint32_t(slot_table_.size());
        slot_table_.insert(slot_table_.end(), instances_[i].materials.begin(), instances_[i].materials.end());
        instance_views_.push_back(v);
        instance_info_.push_back(instances_[i].info);
      }
    } else {
      tlas_stats_ = BvhStatistics();
    }
    counters_.top_level_builds++;
    top_level_dirty_ = false;
  }
  mesh_views_.clear();
  mesh_attribute_views_.assign(meshes_.size(), {});
  for (size_t i = 0; i < meshes_.size(); ++i) {
    const MeshData& m = meshes_[i];
    for (const auto& a : m.attributes) mesh_attribute_views_[i].push_back(MeshAttribute{a.first, 0, a.second.data()});
    mesh_views_.push_back(MeshView{m.nodes.data(), m.vertices.data(), m.smooth ? m.normals.data() : nullptr,
                                   m.uvs.empty() ? nullptr : m.uvs.data(), m.slots.data(), uint32_t(m.slots.size()), 0,
                                   m.texspace_low, vec3(1.0f) / m.texspace_extent, mesh_attribute_views_[i].data(),
                                   uint32_t(mesh_attribute_views_[i].size())});
  }
  SceneView& v = view_;
  if (programs_dirty_) {
    linked_programs_ = link_programs(programs_);
    for (size_t i = 0; i < materials_.size(); ++i) {
      materials_[i].program_begin = linked_programs_.ranges[i].first;
      materials_[i].program_end = linked_programs_.ranges[i].second;
    }
    programs_dirty_ = false;
  }
  v.programs = ShaderProgramsView{linked_programs_.code.data(), linked_programs_.constants.data(),
                                  uint32_t(linked_programs_.code.size()), uint32_t(linked_programs_.constants.size())};
  v.render_origin = vec3(origin_);
  texture_views_.clear();
  for (const TextureData& t : textures_)
    texture_views_.push_back(TextureView{t.pixels.data(), 0, t.width, t.height, t.wrap, t.wrap});
  v.textures = texture_views_.data();
  v.texture_count = uint32_t(texture_views_.size());
  v.tlas_nodes = tlas_nodes_.data();
  v.instances = instance_views_.data();
  v.instance_count = uint32_t(instance_views_.size());
  v.instance_info = instance_info_.data();
  v.mesh_count = uint32_t(mesh_views_.size());
  v.meshes = mesh_views_.data();
  v.materials = materials_.data();
  v.material_slots = slot_table_.data();
  v.material_count = uint32_t(materials_.size());
  std::vector<bool> used = used_materials();
  v.see_through_materials = 0;
  for (size_t i = 0; i < materials_.size(); ++i)
    if (used[i] && (materials_[i].flags & kMaterialSeeThrough)) v.see_through_materials = 1;
  v.has_environment_map = world_.pixels.empty() ? 0u : 1u;
  EnvironmentView& env = v.environment;
  env.color = world_.color * world_.strength;
  env.strength = world_.strength;
  env.image = TextureView{world_.pixels.empty() ? nullptr : world_.pixels.data(), 0, world_.width, world_.height,
                          TextureWrap::kRepeat, TextureWrap::kExtend};
  glm::dmat3 world_to_map = glm::transpose(world_.rotation);
  for (int r = 0; r < 3; ++r)
    env.world_to_map.rows[r] = vec4(float(world_to_map[0][r]), float(world_to_map[1][r]), float(world_to_map[2][r]), 0.0f);
  env.marginal_cdf = environment_distribution_.empty() ? nullptr : environment_distribution_.marginal.data();
  env.conditional_cdf = environment_distribution_.empty() ? nullptr : environment_distribution_.conditional.data();
  build_lights();
  v.instances = instance_views_.data();
  v.lights.lights = lights_.data();
  v.lights.alias = light_table_.data();
  v.lights.tree = light_tree_.nodes.data();
  v.lights.tree_paths = light_tree_.paths.data();
  v.lights.triangle_lights = triangle_lights_.data();
  v.lights.count = uint32_t(lights_.size());
  v.lights.environment = kNoLight;
  v.lights.lamp_count = 0;
  for (uint32_t i = 0; i < lights_.size(); ++i) {
    if (lights_[i].kind == LightKind::kEnvironment) v.lights.environment = i;
    if (is_lamp(lights_[i].kind)) v.lights.lamp_count = i + 1;  // build_lights puts them first
  }
  CameraView& cam = v.camera;
  Matrix4d ct = camera_.to_world;
  cam.origin = vec3(glm::dvec3(ct[3]) - origin_);
  cam.right = glm::normalize(vec3(glm::dvec3(ct[0])));
  cam.up = glm::normalize(vec3(glm::dvec3(ct[1])));
  cam.back = glm::normalize(vec3(glm::dvec3(ct[2])));
  cam.lens_radius = camera_.lens_radius;
  cam.focus_distance = camera_.focus_distance;
  for (int i = 0; i < 4; ++i) cam.window[i] = camera_.window[i];
  cam.clip_near = camera_.clip_near;
  cam.clip_far = camera_.clip_far;
  cam.orthographic = camera_.orthographic ? 1u : 0u;
  return view_;
}

uint32_t feature_mask(const SceneFeatures& f) {
  uint32_t m = 0;
  if (f.triangles) m |= kFeatureTriangles;
  if (f.spheres || f.boxes || f.quads) m |= kFeatureAnalytic;
  if (f.mirror || f.dielectric || f.principled) m |= kFeatureSpecular;  // needs_specular_code()
  if (f.environment_map) m |= kFeatureEnvironmentMap;
  if (f.depth_of_field) m |= kFeatureDepthOfField;
  if (f.programs) m |= kFeaturePrograms | kFeatureSpecular;  // a program may yield any lobe
  if (f.subsurface) m |= kFeatureSubsurface;
  return m;
}

SceneFeatures Scene::features() const {
  SceneFeatures f;
  for (const InstanceData& inst : instances_) {
    switch (inst.shape) {
      case ShapeKind::kMesh:
        f.triangles = true;
        f.smooth_normals |= meshes_[inst.mesh].smooth;
        break;
      case ShapeKind::kSphere: f.spheres = true; break;
      case ShapeKind::kBox: f.boxes = true; break;
      case ShapeKind::kQuad: f.quads = true; break;
    }
  }
  std::vector<bool> used = used_materials();
  for (size_t i = 0; i < materials_.size(); ++i) {
    if (!used[i]) continue;
    const Material& m = materials_[i];
    f.mirror |= m.kind == MaterialKind::kMirror;
    f.dielectric |= m.kind == MaterialKind::kDielectric;
    f.principled |= m.kind == MaterialKind::kPrincipled;
    f.emission |= has_emission(m);
    f.programs |= !programs_[i].empty();
    f.subsurface |= program_has_subsurface(programs_[i]);
  }
  f.environment_map = !world_.pixels.empty();
  f.lamps = uint32_t(lamps_.size());
  f.depth_of_field = camera_.lens_radius > 0.0f;
  return f;
}

}  // namespace cudapt
