// The scene as a backend sees it: plain pointers and counts, valid on the host for the CPU backend and
// in device memory for the CUDA backend. Built by the host Scene (core/src/scene.h); holds no memory.
#pragma once
#include "bvh_node.h"
#include "material.h"
#include "light.h"
#include "ray.h"
#include "math.h"
#include "texture.h"
#include "shader/program.h"

namespace cudapt {

// A per-corner attribute of a mesh (a UV map, a colour attribute, ...) that shader programs read by
// the scene-wide id of its name: 3 RGBA values per triangle, in the mesh's triangle order.
struct MeshAttribute {
  uint32_t id;
  uint32_t pad;
  const vec4* corners;
};

// Triangle data stored in BVH leaf order, so a leaf's triangles are contiguous.
struct MeshView {
  const BvhNode* nodes;
  const vec3* vertices;        // 3 per triangle (p0, p1, p2), object space
  const vec3* normals;         // 3 per triangle (corner normals), or null for flat shading
  const vec2* uvs;             // 3 per triangle (corner UVs), or null
  const uint32_t* material_slots;  // per triangle: index into the instance's slot table
  uint32_t triangle_count;
  uint32_t pad;
  vec3 texspace_low;    // Blender's texture space (Generated coordinates): its lowest corner
  vec3 texspace_scale;  // and 1 / its extent
  const MeshAttribute* attributes;
  uint32_t attribute_count;
  const void* host_bvh = nullptr;  // the CPU backend's Embree BVH of these triangles (host_bvh.h), or none
};

enum class ShapeKind : uint32_t { kMesh = 0, kSphere = 1, kBox = 2, kQuad = 3 };
constexpr uint32_t kShapeKindCount = 4;

struct InstanceView {
  Affine3 to_render;  // object -> render space (world minus the render origin, rounded to float once)
  Affine3 to_object;  // render -> object space
  ShapeKind shape;
  uint32_t mesh;           // for kMesh
  uint32_t visibility;     // the RayKinds that see it (ray.h); beside shape and mesh, which traversal reads too
  uint32_t material_base;  // first entry of this instance's slots in SceneView::material_slots
  uint32_t material_count;
  uint32_t light;  // an emissive sphere, box or quad: its light; a mesh: where LightsView::triangle_lights has its own (else kNoLight)
};

// What Blender's Object Info node reads of an object: its colour and alpha (Object > Viewport Display),
// its random number in [0, 1] and its pass index. Beside InstanceView, in the same order.
struct InstanceInfo {
  vec4 color = vec4(1.0f);
  float random = 0.0f;
  float pass_index = 0.0f;
};

struct EnvironmentView {
  vec3 color;  // constant background radiance when there is no image (already times strength)
  float strength;
  TextureView image;  // wraps in u (longitude), extends in v
  Affine3 world_to_map;  // rotation applied to directions before the lookup
  // Importance-sampling distribution of the map (environment.h): marginal over rows (height + 1
  // entries), conditional per row (height x (width + 1)); null where the map is black.
  const float* marginal_cdf;
  const float* conditional_cdf;
};

struct CameraView {
  vec3 origin;  // render space
  float lens_radius;
  vec3 right, up, back;  // camera axes in render space; the camera looks down -back
  float focus_distance;
  float window[4];  // l, r, b, t of the image window: at distance 1, or in scene units when orthographic
  float clip_near, clip_far;
  uint32_t orthographic;  // 1: parallel rays along -back, starting across the window
};

struct SceneView {
  const BvhNode* tlas_nodes;
  const InstanceView* instances;  // in top-level leaf order
  const InstanceInfo* instance_info;  // in the same order
  uint32_t instance_count;
  uint32_t mesh_count;
  const MeshView* meshes;
  const Material* materials;
  const uint32_t* material_slots;
  uint32_t material_count;
  uint32_t see_through_materials;  // 1: a used material is kMaterialSeeThrough (shadow rays evaluate it)
  uint32_t texture_count;
  const TextureView* textures;  // a texture no used material refers to may be left empty
  uint32_t has_environment_map;
  EnvironmentView environment;
  CameraView camera;
  LightsView lights;
  ShaderProgramsView programs;  // every material's shader program (shader/program.h)
  vec3 render_origin;           // world = render space + render_origin (rounded to float: for shading)
};

}  // namespace cudapt
