// The host side of shader programs (core/include/cudapt/shader/program.h): each material's program as
// the add-on compiled it, checked word by word when it is added (a program that reads outside its
// registers, constants, tables or the scene's textures is a SceneError naming the material and the
// instruction), and every program concatenated into the one code and constant array backends upload.
#pragma once
#include <cudapt/shader/program.h>

#include <string>
#include <vector>

namespace cudapt {

struct ShaderProgram {
  std::vector<uint32_t> code;    // constant operands index `constants`
  std::vector<vec4> constants;
  bool empty() const { return code.empty(); }
  // The program alone as the interpreter reads programs (host memory, for host-side evaluation).
  ShaderProgramsView view() const {
    return ShaderProgramsView{code.data(), constants.data(), uint32_t(code.size()), uint32_t(constants.size())};
  }
};

// Throws SceneError (naming `where`) unless every instruction of p is well formed and in range.
void validate_program(const std::string& where, const ShaderProgram& p, size_t texture_count);

// The textures p's Image instructions sample.
std::vector<uint32_t> program_textures(const ShaderProgram& p);

// Whether p may yield a Transparent closure (light passes the surface unchanged in part).
bool program_is_see_through(const ShaderProgram& p);

// Whether p may yield subsurface scattering (a walk inside the object: kFeatureSubsurface).
bool program_has_subsurface(const ShaderProgram& p);

// All programs, concatenated: ranges[i] = (begin, end) words of programs[i] in code, whose constant
// operands are rebased onto the shared constant array.
struct LinkedPrograms {
  std::vector<uint32_t> code;
  std::vector<vec4> constants;
  std::vector<std::pair<uint32_t, uint32_t>> ranges;
};
LinkedPrograms link_programs(const std::vector<ShaderProgram>& programs);

}  // namespace cudapt
