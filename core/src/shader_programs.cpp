#include "shader_programs.h"

#include <cmath>

#include <cudapt/shader/noise.h>
#include <cudapt/shader/pattern_nodes.h>
#include <cudapt/shader/voronoi.h>

#include "errors.h"

namespace cudapt {

namespace {

// How many modes an op's parameter may name (1: the op has none).
uint32_t mode_count(ShaderOp op) {
  switch (op) {
    case ShaderOp::kMath: return uint32_t(MathMode::kCount);
    case ShaderOp::kVectorMath: return uint32_t(VectorMathMode::kCount);
    case ShaderOp::kMixColor: return uint32_t(BlendMode::kCount);
    case ShaderOp::kMapRange:
    case ShaderOp::kMapRangeVector: return uint32_t(MapRangeMode::kCount);
    case ShaderOp::kClamp: return uint32_t(ClampMode::kCount);
    case ShaderOp::kSeparateColor:
    case ShaderOp::kCombineColor: return uint32_t(ColorMode::kCount);
    case ShaderOp::kGradient: return uint32_t(GradientMode::kCount);
    case ShaderOp::kMapping: return uint32_t(MappingMode::kCount);
    case ShaderOp::kNormalMap: return uint32_t(NormalMapMode::kCount);
    case ShaderOp::kTangent: return uint32_t(TangentMode::kCount);
    case ShaderOp::kEnvironment: return uint32_t(ProjectionMode::kCount);
    case ShaderOp::kImageProjection: return uint32_t(ImageProjection::kCount);
    case ShaderOp::kBumpPoint: return uint32_t(BumpPoint::kCount);
    case ShaderOp::kBump: return uint32_t(BumpMode::kCount);
    case ShaderOp::kVectorRotate: return uint32_t(RotateMode::kCount);
    case ShaderOp::kVectorTransform: return uint32_t(TransformType::kCount);
    case ShaderOp::kNoise:
    case ShaderOp::kWhiteNoise: return uint32_t(NoiseDimensions::kCount);
    case ShaderOp::kWave: return uint32_t(WaveProfile::kCount);
    case ShaderOp::kMagic: return kMagicMaxDepth + 1;
    case ShaderOp::kVoronoi: return 3;  // 1D, 2D and 3D (4D is not modelled)
    case ShaderOp::kPrincipled:
    case ShaderOp::kSubsurface: return 2;  // SubsurfaceMethod
    default: return 1;
  }
}

// The input that names a baked table (its first constant), or -1.
int table_input(ShaderOp op) {
  if (op == ShaderOp::kRamp) return 1;
  if (op == ShaderOp::kCurves) return 3;
  return -1;
}

// Calls visit(op, param, inputs, outputs) for each instruction; throws on a truncated one.
template <typename Visit>
void for_each_instruction(const std::string& where, const std::vector<uint32_t>& code, Visit&& visit) {
  size_t pc = 0, index = 0;
  while (pc < code.size()) {
    const std::string at = where + ": instruction " + std::to_string(index);
    if (pc + 2 > code.size()) throw SceneError(at + " is truncated");
    uint32_t header = code[pc];
    uint32_t op = header & 0xffffu, n_in = (header >> 16) & 0xffu, n_out = header >> 24;
    if (op >= uint32_t(ShaderOp::kCount)) throw SceneError(at + ": unknown op " + std::to_string(op));
    ShaderOpInfo info = shader_op_info(ShaderOp(op));
    if (n_in != info.inputs || n_out != info.outputs)
      throw SceneError(at + " (" + info.name + "): has " + std::to_string(n_in) + " inputs and " +
                       std::to_string(n_out) + " outputs, expected " + std::to_string(info.inputs) + " and " +
                       std::to_string(info.outputs));
    if (pc + instruction_words(header) > code.size()) throw SceneError(at + " (" + info.name + ") is truncated");
    visit(at + " (" + info.name + ")", ShaderOp(op), code[pc + 1], pc + 2, n_in, n_out);
    pc += instruction_words(header);
    ++index;
  }
}

}  // namespace

void validate_program(const std::string& where, const ShaderProgram& p, size_t texture_count) {
  for (size_t i = 0; i < p.constants.size(); ++i)
    if (!is_finite(vec3(p.constants[i])) || !std::isfinite(p.constants[i].w))
      throw SceneError(where + ": constant " + std::to_string(i) + " is not finite");
  // Programs are straight-line code: a register is readable once an earlier instruction wrote it (the
  // registers are scratch that is not cleared, so reading one before would read what the last shading
  // left there).
  bool written[kShaderRegisters] = {};
  for_each_instruction(where, p.code, [&](const std::string& at, ShaderOp op, uint32_t param, size_t first, uint32_t n_in,
                                          uint32_t n_out) {
    if (param_mode(param) >= mode_count(op))
      throw SceneError(at + ": mode " + std::to_string(param_mode(param)) + " out of range");
    if ((op == ShaderOp::kNoise && param_table(param) >= uint32_t(NoiseType::kCount)) ||
        (op == ShaderOp::kVectorRotate && param_table(param) >= uint32_t(RotateDirection::kCount)) ||
        (op == ShaderOp::kWave && param_table(param) >= uint32_t(WaveType::kCount)) ||
        (op == ShaderOp::kVectorTransform &&
         param_table(param) >= uint32_t(TransformSpace::kCount) * uint32_t(TransformSpace::kCount)) ||
        (op == ShaderOp::kVoronoi &&
         param_table(param) >= uint32_t(VoronoiFeature::kCount) * uint32_t(VoronoiMetric::kCount)))
      throw SceneError(at + ": variant " + std::to_string(param_table(param)) + " out of range");
    if (samples_texture(op) && param_table(param) >= texture_count)
      throw SceneError(at + ": texture " + std::to_string(param_table(param)) + " out of range (" +
                       std::to_string(texture_count) + " textures)");
    for (uint32_t k = 0; k < n_in; ++k) {
      uint32_t o = p.code[first + k];
      if (int(k) == table_input(op)) {
        uint32_t n = param_table(param);
        if (o == kOperandNone || !(o & kOperandConstant) || n == 0 ||
            size_t(o & ~kOperandConstant) + n > p.constants.size())
          throw SceneError(at + ": its table of " + std::to_string(n) + " entries is not among the constants");
        continue;
      }
      if (o == kOperandNone) continue;
      if (o & kOperandConstant) {
        if ((o & ~kOperandConstant) >= p.constants.size())
          throw SceneError(at + ": input " + std::to_string(k) + " names constant " +
                           std::to_string(o & ~kOperandConstant) + " of " + std::to_string(p.constants.size()));
      } else if (o >= kShaderRegisters) {
        throw SceneError(at + ": input " + std::to_string(k) + " names register " + std::to_string(o) + " of " +
                         std::to_string(kShaderRegisters));
      } else if (!written[o]) {
        throw SceneError(at + ": input " + std::to_string(k) + " reads register " + std::to_string(o) +
                         " before any instruction writes it");
      }
    }
    for (uint32_t k = 0; k < n_out; ++k) {
      uint32_t o = p.code[first + n_in + k];
      if (o == kOperandNone) continue;
      if (o >= kShaderRegisters)
        throw SceneError(at + ": output " + std::to_string(k) + " names register " + std::to_string(o) + " of " +
                         std::to_string(kShaderRegisters));
      written[o] = true;
    }
  });
}

std::vector<uint32_t> program_textures(const ShaderProgram& p) {
  std::vector<uint32_t> textures;
  for_each_instruction("program", p.code, [&](const std::string&, ShaderOp op, uint32_t param, size_t, uint32_t, uint32_t) {
    if (samples_texture(op)) textures.push_back(param_table(param));
  });
  return textures;
}

bool program_is_see_through(const ShaderProgram& p) {
  bool found = false;
  for_each_instruction("program", p.code, [&](const std::string&, ShaderOp op, uint32_t, size_t, uint32_t, uint32_t) {
    found |= op == ShaderOp::kTransparent;
  });
  return found;
}

bool program_has_subsurface(const ShaderProgram& p) {
  bool found = false;
  for_each_instruction("program", p.code, [&](const std::string&, ShaderOp op, uint32_t, size_t first, uint32_t,
                                               uint32_t) {
    if (op == ShaderOp::kSubsurface) found = true;
    if (op != ShaderOp::kPrincipled) return;
    uint32_t weight = p.code[first + 14];  // Subsurface Weight: computed, or a constant above Cycles' cutoff
    if (weight == kOperandNone) return;
    found |= !(weight & kOperandConstant) || p.constants[weight & ~kOperandConstant].x > 1e-5f;
  });
  return found;
}

LinkedPrograms link_programs(const std::vector<ShaderProgram>& programs) {
  LinkedPrograms linked;
  for (const ShaderProgram& p : programs) {
    uint32_t begin = uint32_t(linked.code.size()), base = uint32_t(linked.constants.size());
    linked.code.insert(linked.code.end(), p.code.begin(), p.code.end());
    linked.constants.insert(linked.constants.end(), p.constants.begin(), p.constants.end());
    for_each_instruction("program", p.code, [&](const std::string&, ShaderOp, uint32_t, size_t first, uint32_t n_in,
                                                uint32_t) {
      for (uint32_t k = 0; k < n_in; ++k) {
        uint32_t& o = linked.code[begin + first + k];
        if (o != kOperandNone && (o & kOperandConstant)) o += base;
      }
    });
    linked.ranges.emplace_back(begin, uint32_t(linked.code.size()));
  }
  return linked;
}

}  // namespace cudapt
