#include "world_program.h"

#include <cudapt/environment.h>
#include <cudapt/shader/eval.h>

namespace cudapt {

std::vector<vec4> bake_world(const ShaderProgram& program, const std::vector<TextureView>& textures, uint32_t width,
                             uint32_t height) {
  SceneView scene{};
  scene.textures = textures.data();
  scene.texture_count = uint32_t(textures.size());
  scene.programs = program.view();
  // The world's shading point, as Cycles sets up a background: the position, Generated and Object
  // coordinates are the ray's direction, the normal and incoming direction point back along it.
  CameraView camera{};
  camera.right = vec3(1.0f, 0.0f, 0.0f);
  camera.up = vec3(0.0f, 1.0f, 0.0f);
  camera.back = vec3(0.0f, 0.0f, 1.0f);
  ShaderGlobals g{};
  g.camera = &camera;
  std::vector<vec4> pixels(size_t(width) * height);
  std::vector<vec4> registers(kShaderRegisters);
  ClosureSet set;
  for (uint32_t y = 0; y < height; ++y)
    for (uint32_t x = 0; x < width; ++x) {
      float sin_theta;
      vec3 d = environment_map_direction(vec2((float(x) + 0.5f) / float(width), 1.0f - (float(y) + 0.5f) / float(height)),
                                         sin_theta);
      g.position = g.object_position = g.generated = d;
      g.normal = g.true_normal = g.incoming = -d;
      eval_program(scene, 0, uint32_t(program.code.size()), g, set, registers.data());
      vec3 e = glm::max(set.emission, vec3(0.0f));
      pixels[size_t(y) * width + x] = is_finite(e) ? vec4(e, 1.0f) : vec4(0.0f, 0.0f, 0.0f, 1.0f);
    }
  return pixels;
}

}  // namespace cudapt
