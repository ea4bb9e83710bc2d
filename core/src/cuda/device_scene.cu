// DeviceScene::upload: the host scene's arrays into device buffers, and the view of them.
#include "device_scene.h"

#include "../scene.h"

namespace cudapt {

void DeviceScene::upload(const Scene& scene, const SceneView& host) {
  view_ = host;
  tlas_.upload(scene.top_level_nodes());
  instances_.upload(host.instances, host.instance_count);
  instance_info_.upload(host.instance_info, host.instance_count);
  view_.tlas_nodes = tlas_.data();
  view_.instances = instances_.data();
  view_.instance_info = instance_info_.data();
  upload_meshes(scene, host);
  materials_.upload(host.materials, host.material_count);
  slots_.upload(scene.material_slot_table());
  program_code_.upload(host.programs.code, host.programs.code_size);
  program_constants_.upload(host.programs.constants, host.programs.constant_count);
  view_.materials = materials_.data();
  view_.material_slots = slots_.data();
  view_.programs.code = program_code_.data();
  view_.programs.constants = program_constants_.data();
  upload_textures(scene, host);
  upload_lights(scene);
}

void DeviceScene::upload_meshes(const Scene& scene, const SceneView& host) {
  std::vector<MeshView> meshes(host.mesh_count);
  mesh_nodes_.resize(host.mesh_count);
  mesh_vertices_.resize(host.mesh_count);
  mesh_normals_.resize(host.mesh_count);
  mesh_slots_.resize(host.mesh_count);
  mesh_uvs_.resize(host.mesh_count);
  mesh_attribute_data_.resize(host.mesh_count);
  mesh_attributes_.resize(host.mesh_count);
  for (uint32_t m = 0; m < host.mesh_count; ++m) {
    const MeshData& data = scene.meshes()[m];
    mesh_nodes_[m].upload(data.nodes);
    mesh_vertices_[m].upload(data.vertices);
    mesh_slots_[m].upload(data.slots);
    if (data.smooth) mesh_normals_[m].upload(data.normals);
    mesh_uvs_[m].upload(data.uvs);
    meshes[m] = host.meshes[m];
    meshes[m].nodes = mesh_nodes_[m].data();
    meshes[m].vertices = mesh_vertices_[m].data();
    meshes[m].normals = data.smooth ? mesh_normals_[m].data() : nullptr;
    meshes[m].uvs = data.uvs.empty() ? nullptr : mesh_uvs_[m].data();
    meshes[m].material_slots = mesh_slots_[m].data();
    mesh_attribute_data_[m].resize(data.attributes.size());
    std::vector<MeshAttribute> attributes;
    for (size_t a = 0; a < data.attributes.size(); ++a) {
      mesh_attribute_data_[m][a].upload(data.attributes[a].second);
      attributes.push_back(MeshAttribute{data.attributes[a].first, 0, mesh_attribute_data_[m][a].data()});
    }
    mesh_attributes_[m].upload(attributes);
    meshes[m].attributes = mesh_attributes_[m].data();
  }
  meshes_.upload(meshes);
  view_.meshes = meshes_.data();
}

void DeviceScene::upload_textures(const Scene& scene, const SceneView& host) {
  view_.environment.marginal_cdf = nullptr;
  view_.environment.conditional_cdf = nullptr;
  view_.environment.image.pixels = nullptr;
  view_.environment.image.texture = 0;
  if (host.has_environment_map) view_.environment.image = env_image_.upload(host.environment.image);
  const EnvironmentDistribution& distribution = scene.environment_distribution();
  if (!distribution.empty()) {
    env_marginal_.upload(distribution.marginal);
    env_conditional_.upload(distribution.conditional);
    view_.environment.marginal_cdf = env_marginal_.data();
    view_.environment.conditional_cdf = env_conditional_.data();
  }
  std::vector<bool> used = scene.used_textures();
  textures_ = std::vector<DeviceTexture>(host.texture_count);
  std::vector<TextureView> texture_views(host.texture_count, TextureView{});
  for (uint32_t t = 0; t < host.texture_count; ++t)
    if (used[t]) texture_views[t] = textures_[t].upload(host.textures[t]);
  texture_views_.upload(texture_views);
  view_.textures = texture_views_.data();
}

void DeviceScene::upload_lights(const Scene& scene) {
  lights_.upload(scene.lights());
  light_table_.upload(scene.light_table());
  light_tree_.upload(scene.light_tree().nodes);
  light_tree_paths_.upload(scene.light_tree().paths);
  triangle_lights_.upload(scene.triangle_lights());
  view_.lights.lights = lights_.data();
  view_.lights.alias = light_table_.data();
  view_.lights.tree = light_tree_.data();
  view_.lights.tree_paths = light_tree_paths_.data();
  view_.lights.triangle_lights = triangle_lights_.data();
}

}  // namespace cudapt
