// The host scene: validated geometry, materials, camera and world; the per-mesh BVHs (built once per
// mesh) and the top-level BVH over instances (rebuilt when an instance or the camera moves). It hands
// backends a SceneView of pointers into its own arrays.
#pragma once
#include <cudapt/features.h>
#include <cudapt/host_bvh.h>
#include <cudapt/ray.h>
#include <cudapt/scene_view.h>

#include <atomic>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "bvh_build.h"
#include "cpu/embree_bvh.h"
#include "environment_distribution.h"
#include "light_tree_build.h"
#include "shader_programs.h"

namespace cudapt {

using Matrix4d = glm::dmat4;  // column-major, as GLM keeps it

struct MeshData {
  std::string name;
  Aabb bounds;
  bool smooth = false;
  uint32_t slot_count = 1;  // 1 + the largest material slot used by a triangle
  // Triangles in the caller's order until the shared BVH is built (prepare), then in its leaf order.
  std::vector<BvhNode> nodes;  // empty until then
  std::vector<vec3> vertices;
  std::vector<vec3> normals;
  std::vector<uint32_t> slots;
  std::vector<vec2> uvs;                 // 3 per triangle, or empty
  std::vector<uint32_t> triangle_index;  // original index of each reordered triangle
  BvhStatistics bvh;
  vec3 texspace_low = vec3(0.0f), texspace_extent = vec3(1.0f);  // Blender's texture space (Generated)
  // Per-corner attributes by scene-wide id (shader programs' attribute instruction), in BVH order.
  std::vector<std::pair<uint32_t, std::vector<vec4>>> attributes;
  // The CPU backend's Embree BVH of the same triangles, built when a CPU render first needs it.
  mutable std::shared_ptr<const HostBvh> host_bvh;
};

struct InstanceData {
  std::string name;
  ShapeKind shape;
  uint32_t mesh;
  Matrix4d to_world;
  std::vector<uint32_t> materials;
  uint32_t visibility = kVisibleToAll;  // the RayKinds that see it
  InstanceInfo info;
};

struct CameraData {
  Matrix4d to_world = Matrix4d(1.0);
  float window[4] = {-1.0f, 1.0f, -1.0f, 1.0f};
  float lens_radius = 0.0f;
  float focus_distance = 1.0f;
  float clip_near = 0.0f;
  float clip_far = 0.0f;  // 0: unlimited
  bool orthographic = false;  // the window is then in scene units on the camera's plane
};

struct WorldData {
  vec3 color = vec3(0.0f);
  float strength = 1.0f;
  std::vector<vec4> pixels;
  uint32_t width = 0, height = 0;
  glm::dmat3 rotation = glm::dmat3(1.0);  // map -> world
};

struct TextureData {
  std::string name;
  std::vector<vec4> pixels;  // linear RGBA, row 0 at the top
  uint32_t width = 0, height = 0;
  TextureWrap wrap = TextureWrap::kRepeat;
};

// A Blender lamp, in world space. The light's frame is to_world: it sits at the translation and, like
// Blender's lamps, shines down its -Z axis (spot, sun, area); an area light's X and Y axes (with the
// object's scale) span its shape.
struct LightData {
  std::string name;
  LightKind kind = LightKind::kPoint;  // point, spot, sun, rectangle or ellipse
  Matrix4d to_world = Matrix4d(1.0);
  vec3 power = vec3(0.0f);  // colour x watts; a sun: colour x irradiance (W/m^2)
  float radius = 0.0f;      // point, spot
  bool soft_falloff = false;
  float spot_angle = 0.0f;  // full cone angle, radians
  float spot_blend = 0.0f;
  float sun_angle = 0.0f;   // angular diameter, radians
  float size_x = 0.0f, size_y = 0.0f;  // area lights: full edge lengths or diameters
  bool visible_camera = false;         // Blender 5.0's default: lamps are not seen by the camera
  bool cast_shadow = true;             // false: nothing blocks its light
};

// What the scene contains: only these are uploaded and compiled for.
struct SceneFeatures {
  bool triangles = false, spheres = false, boxes = false, quads = false;
  bool smooth_normals = false;
  bool mirror = false, dielectric = false, principled = false, emission = false;
  bool environment_map = false;
  bool depth_of_field = false;
  bool programs = false;  // some used material has a shader program
  bool subsurface = false;  // and one of them may scatter under the surface
  uint32_t lamps = 0;
};

// The compile-time feature bits (core/include/cudapt/features.h) a scene with these features needs.
uint32_t feature_mask(const SceneFeatures& f);

struct BuildCounters {
  uint64_t mesh_bvh_builds = 0;
  uint64_t host_bvh_builds = 0;  // Embree's, for CPU renders (each mesh once)
  uint64_t top_level_builds = 0;
};

class Scene {
 public:
  // Each add_* validates its input and throws SceneError naming the object, field and value.
  // corner_normals, corner_uvs and material_ids may be null. texspace: Blender's texture space as
  // (lowest corner, extent), 6 floats; null: the bounding box, as Blender's automatic one.
  uint32_t add_mesh(const std::string& name, const float* positions, size_t vertex_count,
                    const int32_t* indices, size_t triangle_count, const float* corner_normals,
                    const int32_t* material_ids, const float* corner_uvs = nullptr, const float* texspace = nullptr);
  // Attribute `id` of a mesh: RGBA per triangle corner (triangle_count x 3 x 4 floats, in the order the
  // triangles were given); a shader program's attribute instruction with that id reads it.
  void add_mesh_attribute(uint32_t mesh, uint32_t id, const float* corners);
  uint32_t add_texture(TextureData texture);
  const std::vector<TextureData>& textures() const { return textures_; }
  // Which textures a material of some instance refers to: only those are uploaded to a device.
  std::vector<bool> used_textures() const;
  // Which materials some instance refers to (the others are neither uploaded for nor compiled for).
  std::vector<bool> used_materials() const;
  // program: the material's shader program (empty: the fixed models of m alone).
  uint32_t add_material(const std::string& name, const Material& m, ShaderProgram program = {});
  // Replaces material i: a material edit never touches geometry or BVHs.
  void set_material(uint32_t index, const Material& m, ShaderProgram program = {});
  // visibility: the RayKinds (ray.h) that see the instance.
  uint32_t add_instance(const std::string& name, ShapeKind shape, uint32_t mesh, const Matrix4d& to_world,
                        const std::vector<uint32_t>& materials, uint32_t visibility = kVisibleToAll,
                        const InstanceInfo& info = {});
  void set_instance_transform(uint32_t instance, const Matrix4d& to_world);
  void set_camera(const CameraData& camera);
  void set_world(const WorldData& world);
  // The world as its Background's shader program, baked into a width x height map (world_program.h);
  // the program's images must be among the scene's textures already.
  void set_world_program(const ShaderProgram& program, uint32_t width, uint32_t height);
  uint32_t add_light(const LightData& light);
  void clear_lights();
  uint32_t instance_count() const { return uint32_t(instances_.size()); }

  // Rebuilds what changed (the top level only) and returns the view backends render from. While a
  // render holds the scene nothing is rebuilt: the view it renders from stays valid.
  // Also the own BVHs of the meshes of fewer than shared_below triangles, which the shared traversal walks
  // (every mesh for the GPU and the CPU without Embree: kAllMeshes; the small ones for the CPU with it),
  // each built once (putting the mesh's triangles in their order); the others are left unbuilt.
  const SceneView& prepare(uint32_t shared_below = kAllMeshes);

  SceneFeatures features() const;
  const std::vector<MeshData>& meshes() const { return meshes_; }
  const std::vector<InstanceData>& instances() const { return instances_; }
  const BvhStatistics& top_level_statistics() const { return tlas_stats_; }
  const BuildCounters& build_counters() const { return counters_; }
  // Mesh i's Embree BVH for the CPU backend, built on first use and kept with the mesh; null in builds
  // without Embree.
  const HostBvh* host_bvh(uint32_t i) const;
  const CameraData& camera() const { return camera_; }
  const WorldData& world() const { return world_; }
  glm::dvec3 render_origin() const { return origin_; }
  uint32_t material_count() const { return uint32_t(materials_.size()); }
  // What next-event estimation samples, rebuilt by prepare(); the alias table matches lights().
  const std::vector<Light>& lights() const { return lights_; }
  const std::vector<AliasEntry>& light_table() const { return light_table_; }
  const LightTree& light_tree() const { return light_tree_; }
  const std::vector<uint32_t>& triangle_lights() const { return triangle_lights_; }
  const EnvironmentDistribution& environment_distribution() const { return environment_distribution_; }
  const std::vector<BvhNode>& top_level_nodes() const { return tlas_nodes_; }
  const std::vector<uint32_t>& material_slot_table() const { return slot_table_; }
  // instance_order()[leaf slot] = index returned by add_instance.
  const std::vector<uint32_t>& instance_order() const { return instance_order_; }

  // Renders hold the scene; changing it meanwhile is refused rather than racing with them.
  bool in_use() const { return users_.load() > 0; }
  void acquire() { users_++; }
  void release() { users_--; }

 private:
  void check_not_rendering(const char* what) const;
  void check_transform(const std::string& name, const Matrix4d& m) const;
  void validate_material(const std::string& name, const Material& m) const;
  void build_lights();

  std::vector<MeshData> meshes_;
  std::vector<InstanceData> instances_;
  std::vector<Material> materials_;   // program ranges set by prepare()
  std::vector<ShaderProgram> programs_;  // one per material
  LinkedPrograms linked_programs_;
  bool programs_dirty_ = true;
  std::vector<TextureData> textures_;
  std::vector<TextureView> texture_views_;
  std::vector<std::string> material_names_;
  CameraData camera_;
  WorldData world_;
  EnvironmentDistribution environment_distribution_;
  std::vector<LightData> lamps_;
  std::vector<Light> lights_;
  std::vector<AliasEntry> light_table_;
  LightTree light_tree_;
  std::vector<uint32_t> triangle_lights_;  // LightsView::triangle_lights

  bool top_level_dirty_ = true;
  glm::dvec3 origin_ = glm::dvec3(0.0);
  std::vector<BvhNode> tlas_nodes_;
  std::vector<InstanceView> instance_views_;
  std::vector<InstanceInfo> instance_info_;
  std::vector<uint32_t> instance_order_;
  std::vector<uint32_t> slot_table_;
  std::vector<MeshView> mesh_views_;
  std::vector<std::vector<MeshAttribute>> mesh_attribute_views_;
  BvhStatistics tlas_stats_;
  mutable BuildCounters counters_;  // (host_bvh builds from const renders count too)
  mutable std::mutex host_bvh_mutex_;
  void build_shared_bvh(MeshData& mesh);
  SceneView view_{};
  std::atomic<int> users_{0};
};

}  // namespace cudapt
