// A world's shader program (its Background's node tree) baked into the equirectangular map that the
// backends look up and importance-sample, by the same interpreter that shades surfaces: the world is
// then one image whatever nodes made it, as Cycles too samples its world from a baked map.
#pragma once
#include <cudapt/math.h>
#include <cudapt/texture.h>

#include <vector>

#include "shader_programs.h"

namespace cudapt {

// width x height RGBA texels, row 0 at the top (the world map's layout); each the program's emission
// for the direction through its centre.
std::vector<vec4> bake_world(const ShaderProgram& program, const std::vector<TextureView>& textures, uint32_t width,
                             uint32_t height);

}  // namespace cudapt
