// The material record shared by both backends. Mirror and dielectric take a roughness (GGX) too.
#pragma once
#include "math.h"

namespace cudapt {

enum class MaterialKind : uint32_t {
  kDiffuse = 0,     // Lambertian reflection of base_color
  kMirror = 1,      // perfect specular reflection tinted by specular_color
  kDielectric = 2,  // smooth glass: reflection tinted by specular_color, transmission by base_color
  kEmission = 3,    // emits and absorbs: the path ends there
  kPrincipled = 4,  // Blender's Principled BSDF: base_color, metallic, roughness, ior, transmission
};
constexpr uint32_t kMaterialKindCount = 5;

enum MaterialFlags : uint32_t {
  kMaterialOneSidedEmission = 1u << 0,  // emits only on the side the geometric normal faces
  kMaterialSingleScatter = 1u << 1,     // GGX lobes without multiple-scattering compensation (Cycles' "GGX")
  // Set by the scene, not the caller: the shader program may yield a Transparent closure, so shadow
  // rays evaluate it where they meet the surface (shadow.h) instead of stopping there.
  kMaterialSeeThrough = 1u << 2,
};

constexpr int32_t kNoTexture = -1;

// Principled's Thin Film: a film of this thickness (nm) and index over the specular layer and the metal
// (thin_film.h); thickness 0 is none.
struct ThinFilm {
  float thickness = 0.0f;
  float ior = 1.33f;
};

// Subsurface scattering under a Principled base or as the Subsurface Scattering node: a share `weight`
// of the diffuse base enters the surface and walks inside the object (subsurface.h makes the medium).
// radius: Radius x Scale per channel; entry_ior and entry_alpha: the GGX refraction that takes the light
// in; weight 0 is none.
enum class SubsurfaceMethod : uint32_t { kRandomWalk = 0, kRandomWalkSkin = 1 };
struct Subsurface {
  float weight = 0.0f;
  vec3 radius = vec3(0.0f);
  float anisotropy = 0.0f;
  float entry_ior = 1.4f;
  float entry_alpha = 1.0f;
  SubsurfaceMethod method = SubsurfaceMethod::kRandomWalk;
};

struct Material {
  vec3 base_color;
  MaterialKind kind;
  vec3 specular_color;
  float ior;
  vec3 emission;  // radiance, W / (sr m^2), added on hit for every kind
  uint32_t flags;
  float roughness;
  float metallic;
  float transmission;
  int32_t base_color_texture = kNoTexture;  // index into SceneView::textures
  int32_t roughness_texture = kNoTexture;   // luminance of the image replaces roughness
  int32_t metallic_texture = kNoTexture;    // luminance of the image replaces metallic
  int32_t normal_texture = kNoTexture;      // tangent-space normal map (meshes with UVs)
  float normal_strength = 1.0f;             // Blender's Normal Map strength: 0 = the surface's own normal
  float diffuse_roughness = 0.0f;           // Principled: the base's Oren-Nayar roughness (shader programs set it)
  // Anisotropic GGX (Principled and Glossy): alpha / aspect along the shading point's tangent and
  // alpha * aspect across it; 1 is isotropic (shader programs set it with the tangent, and without a
  // tangent the lobes stay isotropic).
  float aspect = 1.0f;
  ThinFilm thin_film;  // Principled (shader programs set it)
  Subsurface subsurface;  // Principled and the diffuse kind (shader programs set it)
  // A shader program (shader/program.h): words [program_begin, program_end) of SceneView::programs.
  // When it has one, the program's closures shade the surface and the fields above only give the
  // constant emission that light sampling knows (the program may add more).
  uint32_t program_begin = 0;
  uint32_t program_end = 0;
};

CUDAPT_HD inline bool has_program(const Material& m) { return m.program_end > m.program_begin; }

CUDAPT_HD inline bool has_emission(const Material& m) {
  return m.emission.x > 0.0f || m.emission.y > 0.0f || m.emission.z > 0.0f;
}

// Whether shading m needs the code kFeatureSpecular compiles (features.h): every kind but diffuse and
// emission. A scene with none of these gets kernels without it; a path queue of them alone, too.
CUDAPT_HD inline bool needs_specular_code(const Material& m) {
  return m.kind == MaterialKind::kMirror || m.kind == MaterialKind::kDielectric || m.kind == MaterialKind::kPrincipled ||
         has_program(m);
}

}  // namespace cudapt
