// A scene's arrays on one device: every buffer and texture the kernels read, uploaded from the host
// scene, and the SceneView of device pointers into them. Only what the scene requires goes up: textures
// no used material refers to stay empty views, smooth normals only for smooth meshes.
#pragma once
#include <cudapt/scene_view.h>

#include <vector>

#include "device_buffer.h"
#include "device_texture.h"

namespace cudapt {

class Scene;

class DeviceScene {
 public:
  // Replaces whatever was uploaded before; host is the scene's prepared host view.
  void upload(const Scene& scene, const SceneView& host);
  const SceneView& view() const { return view_; }

 private:
  void upload_meshes(const Scene& scene, const SceneView& host);
  void upload_textures(const Scene& scene, const SceneView& host);
  void upload_lights(const Scene& scene);

  SceneView view_{};
  DeviceBuffer<BvhNode> tlas_;
  DeviceBuffer<InstanceView> instances_;
  DeviceBuffer<InstanceInfo> instance_info_;
  // Per mesh: its BVH, vertices, normals (smooth meshes), material slots, UVs and attributes (each
  // attribute's corners, then the table of (id, pointer) the programs search).
  std::vector<DeviceBuffer<BvhNode>> mesh_nodes_;
  std::vector<DeviceBuffer<vec3>> mesh_vertices_, mesh_normals_;
  std::vector<DeviceBuffer<uint32_t>> mesh_slots_;
  std::vector<DeviceBuffer<vec2>> mesh_uvs_;
  std::vector<std::vector<DeviceBuffer<vec4>>> mesh_attribute_data_;
  std::vector<DeviceBuffer<MeshAttribute>> mesh_attributes_;
  DeviceBuffer<MeshView> meshes_;
  DeviceBuffer<Material> materials_;
  DeviceBuffer<uint32_t> slots_;
  DeviceBuffer<uint32_t> program_code_;
  DeviceBuffer<vec4> program_constants_;
  DeviceTexture env_image_;
  DeviceBuffer<float> env_marginal_, env_conditional_;
  std::vector<DeviceTexture> textures_;
  DeviceBuffer<TextureView> texture_views_;
  DeviceBuffer<Light> lights_;
  DeviceBuffer<AliasEntry> light_table_;
  DeviceBuffer<LightTreeNode> light_tree_;
  DeviceBuffer<uint32_t> light_tree_paths_;
  DeviceBuffer<uint32_t> triangle_lights_;
};

}  // namespace cudapt
