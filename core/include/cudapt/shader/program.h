// Shader programs: a material's or world's node tree compiled (by the add-on, addon/shader_program.py)
// into a flat list of node instructions over registers and constants, evaluated per shading point by
// eval.h on both backends. The tables below are the one declaration of every instruction and mode: the
// bindings hand them to Python by name, so the compiler and the evaluator cannot disagree on a number.
//
// Encoding, in 32-bit words: a header (op | inputs << 16 | outputs << 24), a parameter word (mode |
// flags << 8 | texture index << 16), then one word per input operand and one per output register.
// An input is a register index, a constant (kOperandConstant | index into the scene's constant pool)
// or kOperandNone (the input's default: the shading normal for normals). An output of kOperandNone is
// not written.
#pragma once
#include "../math.h"

namespace cudapt {

// X(enum, name, inputs, outputs). Closure instructions take their mix weight first.
#define CUDAPT_SHADER_OPS(X)                   \
  X(kMath, "math", 3, 1)                       \
  X(kVectorMath, "vector_math", 4, 2)          \
  X(kMixFloat, "mix_float", 3, 1)              \
  X(kMixVector, "mix_vector", 3, 1)            \
  X(kMixColor, "mix_color", 3, 1)              \
  X(kMapRange, "map_range", 6, 1)              \
  X(kMapRangeVector, "map_range_vector", 6, 1) \
  X(kClamp, "clamp", 3, 1)                     \
  X(kInvert, "invert", 2, 1)                   \
  X(kGamma, "gamma", 2, 1)                     \
  X(kBrightContrast, "bright_contrast", 3, 1)  \
  X(kHueSaturation, "hue_saturation", 5, 1)    \
  X(kRgbToBw, "rgb_to_bw", 1, 1)               \
  X(kSeparateColor, "separate_color", 1, 3)    \
  X(kCombineColor, "combine_color", 3, 1)      \
  X(kSeparateXyz, "separate_xyz", 1, 3)        \
  X(kCombineXyz, "combine_xyz", 3, 1)          \
  X(kRamp, "ramp", 2, 2)                       \
  X(kCurves, "curves", 4, 1)                   \
  X(kChecker, "checker", 4, 2)                 \
  X(kGradient, "gradient", 1, 2)               \
  X(kNoise, "noise", 9, 2)                     \
  X(kWhiteNoise, "white_noise", 2, 2)          \
  X(kVoronoi, "voronoi", 9, 4)                 \
  X(kWave, "wave", 7, 2)                       \
  X(kMagic, "magic", 3, 2)                     \
  X(kBrick, "brick", 14, 2)                    \
  X(kImage, "image", 1, 2)                     \
  X(kImageProjection, "image_projection", 1, 1) \
  X(kImageBox, "image_box", 2, 2)              \
  X(kEnvironment, "environment", 1, 1)         \
  X(kTexCoord, "tex_coord", 0, 7)              \
  X(kGeometry, "geometry", 0, 6)               \
  X(kFresnel, "fresnel", 2, 1)                 \
  X(kLayerWeight, "layer_weight", 2, 2)        \
  X(kMapping, "mapping", 4, 1)                 \
  X(kVectorRotate, "vector_rotate", 5, 1)      \
  X(kVectorTransform, "vector_transform", 1, 1) \
  X(kNormalMap, "normal_map", 2, 1)            \
  X(kBumpPoint, "bump_point", 1, 0)            \
  X(kBump, "bump", 7, 1)                       \
  X(kLightPath, "light_path", 0, 13)           \
  X(kAttribute, "attribute", 0, 3)             \
  X(kObjectInfo, "object_info", 0, 5)          \
  X(kTangent, "tangent", 0, 1)                 \
  X(kPrincipled, "principled", 19, 0)          \
  X(kCoat, "coat", 6, 1)                       \
  X(kSheen, "sheen", 5, 1)                      \
  X(kDiffuse, "diffuse", 3, 0)                 \
  X(kOrenNayar, "oren_nayar", 4, 0)            \
  X(kGlossy, "glossy", 7, 0)                   \
  X(kGlass, "glass", 5, 0)                     \
  X(kTransparent, "transparent", 2, 0)         \
  X(kTranslucent, "translucent", 3, 0)         \
  X(kSubsurface, "subsurface", 8, 0)           \
  X(kEmission, "emission", 3, 0)

#define CUDAPT_SHADER_ENUM(e, name, ...) e,
enum class ShaderOp : uint32_t { CUDAPT_SHADER_OPS(CUDAPT_SHADER_ENUM) kCount };

// Modes (the parameter word's low byte), each list in Blender's own names.
#define CUDAPT_MATH_MODES(X)                                                                               \
  X(kAdd, "ADD") X(kSubtract, "SUBTRACT") X(kMultiply, "MULTIPLY") X(kDivide, "DIVIDE")                    \
  X(kMultiplyAdd, "MULTIPLY_ADD") X(kPower, "POWER") X(kLogarithm, "LOGARITHM") X(kSqrt, "SQRT")          \
  X(kInverseSqrt, "INVERSE_SQRT") X(kAbsolute, "ABSOLUTE") X(kExponent, "EXPONENT")                       \
  X(kMinimum, "MINIMUM") X(kMaximum, "MAXIMUM") X(kLessThan, "LESS_THAN") X(kGreaterThan, "GREATER_THAN") \
  X(kSign, "SIGN") X(kCompare, "COMPARE") X(kSmoothMin, "SMOOTH_MIN") X(kSmoothMax, "SMOOTH_MAX")         \
  X(kRound, "ROUND") X(kFloor, "FLOOR") X(kCeil, "CEIL") X(kTrunc, "TRUNC") X(kFract, "FRACT")            \
  X(kModulo, "MODULO") X(kFlooredModulo, "FLOORED_MODULO") X(kWrap, "WRAP") X(kSnap, "SNAP")              \
  X(kPingPong, "PINGPONG") X(kSine, "SINE") X(kCosine, "COSINE") X(kTangent, "TANGENT")                   \
  X(kArcSine, "ARCSINE") X(kArcCosine, "ARCCOSINE") X(kArcTangent, "ARCTANGENT")                          \
  X(kArcTan2, "ARCTAN2") X(kSinh, "SINH") X(kCosh, "COSH") X(kTanh, "TANH") X(kRadians, "RADIANS")        \
  X(kDegrees, "DEGREES")

#define CUDAPT_VECTOR_MATH_MODES(X)                                                                        \
  X(kAdd, "ADD") X(kSubtract, "SUBTRACT") X(kMultiply, "MULTIPLY") X(kDivide, "DIVIDE")                    \
  X(kMultiplyAdd, "MULTIPLY_ADD") X(kCross, "CROSS_PRODUCT") X(kProject, "PROJECT") X(kReflect, "REFLECT") \
  X(kRefract, "REFRACT") X(kFaceforward, "FACEFORWARD") X(kDot, "DOT_PRODUCT") X(kDistance, "DISTANCE")   \
  X(kLength, "LENGTH") X(kScale, "SCALE") X(kNormalize, "NORMALIZE") X(kAbsolute, "ABSOLUTE")             \
  X(kPower, "POWER") X(kSign, "SIGN") X(kMinimum, "MINIMUM") X(kMaximum, "MAXIMUM") X(kFloor, "FLOOR")    \
  X(kCeil, "CEIL") X(kFraction, "FRACTION") X(kModulo, "MODULO") X(kWrap, "WRAP") X(kSnap, "SNAP")        \
  X(kRound, "ROUND") X(kSine, "SINE") X(kCosine, "COSINE") X(kTangent, "TANGENT")

#define CUDAPT_BLEND_MODES(X)                                                                              \
  X(kMix, "MIX") X(kDarken, "DARKEN") X(kMultiply, "MULTIPLY") X(kBurn, "BURN") X(kLighten, "LIGHTEN")     \
  X(kScreen, "SCREEN") X(kDodge, "DODGE") X(kAdd, "ADD") X(kOverlay, "OVERLAY") X(kSoftLight, "SOFT_LIGHT") \
  X(kLinearLight, "LINEAR_LIGHT") X(kDifference, "DIFFERENCE") X(kExclusion, "EXCLUSION")                 \
  X(kSubtract, "SUBTRACT") X(kDivide, "DIVIDE") X(kHue, "HUE") X(kSaturation, "SATURATION")               \
  X(kColor, "COLOR") X(kValue, "VALUE")

#define CUDAPT_MAP_RANGE_MODES(X) X(kLinear, "LINEAR") X(kStepped, "STEPPED") X(kSmoothStep, "SMOOTHSTEP") X(kSmootherStep, "SMOOTHERSTEP")
#define CUDAPT_CLAMP_MODES(X) X(kMinMax, "MINMAX") X(kRange, "RANGE")
#define CUDAPT_COLOR_MODES(X) X(kRgb, "RGB") X(kHsv, "HSV") X(kHsl, "HSL")
#define CUDAPT_GRADIENT_MODES(X)                                                                         \
  X(kLinear, "LINEAR") X(kQuadratic, "QUADRATIC") X(kEasing, "EASING") X(kDiagonal, "DIAGONAL")          \
  X(kSpherical, "SPHERICAL") X(kQuadraticSphere, "QUADRATIC_SPHERE") X(kRadial, "RADIAL")
#define CUDAPT_MAPPING_MODES(X) X(kPoint, "POINT") X(kTexture, "TEXTURE") X(kVector, "VECTOR") X(kNormal, "NORMAL")
#define CUDAPT_NORMAL_MAP_MODES(X) X(kTangent, "TANGENT") X(kObject, "OBJECT") X(kWorld, "WORLD")
#define CUDAPT_TANGENT_MODES(X) X(kAxisX, "X") X(kAxisY, "Y") X(kAxisZ, "Z")
#define CUDAPT_ROTATE_MODES(X) \
  X(kAxisAngle, "AXIS_ANGLE") X(kAxisX, "X_AXIS") X(kAxisY, "Y_AXIS") X(kAxisZ, "Z_AXIS") X(kEulerXyz, "EULER_XYZ")
#define CUDAPT_ROTATE_DIRECTIONS(X) X(kForward, "FORWARD") X(kInverse, "INVERSE")
#define CUDAPT_TRANSFORM_TYPES(X) X(kPoint, "POINT") X(kVector, "VECTOR") X(kNormal, "NORMAL")
#define CUDAPT_TRANSFORM_SPACES(X) X(kWorld, "WORLD") X(kObject, "OBJECT") X(kCamera, "CAMERA")
#define CUDAPT_BUMP_POINTS(X) X(kCentre, "CENTRE") X(kAlongX, "X") X(kAlongY, "Y")
#define CUDAPT_BUMP_MODES(X) X(kOutward, "OUTWARD") X(kInverted, "INVERTED")
#define CUDAPT_PROJECTION_MODES(X) X(kEquirectangular, "EQUIRECTANGULAR") X(kMirrorBall, "MIRROR_BALL")
#define CUDAPT_IMAGE_PROJECTIONS(X) X(kSphere, "SPHERE") X(kTube, "TUBE")
// Principled's and the Subsurface Scattering node's method (material.h's SubsurfaceMethod).
#define CUDAPT_SUBSURFACE_METHODS(X) X(kRandomWalk, "RANDOM_WALK") X(kRandomWalkSkin, "RANDOM_WALK_SKIN")

#define CUDAPT_MODE_ENUM(e, name) e,
enum class MathMode : uint32_t { CUDAPT_MATH_MODES(CUDAPT_MODE_ENUM) kCount };
enum class VectorMathMode : uint32_t { CUDAPT_VECTOR_MATH_MODES(CUDAPT_MODE_ENUM) kCount };
enum class BlendMode : uint32_t { CUDAPT_BLEND_MODES(CUDAPT_MODE_ENUM) kCount };
enum class MapRangeMode : uint32_t { CUDAPT_MAP_RANGE_MODES(CUDAPT_MODE_ENUM) kCount };
enum class ClampMode : uint32_t { CUDAPT_CLAMP_MODES(CUDAPT_MODE_ENUM) kCount };
enum class ColorMode : uint32_t { CUDAPT_COLOR_MODES(CUDAPT_MODE_ENUM) kCount };
enum class GradientMode : uint32_t { CUDAPT_GRADIENT_MODES(CUDAPT_MODE_ENUM) kCount };
enum class MappingMode : uint32_t { CUDAPT_MAPPING_MODES(CUDAPT_MODE_ENUM) kCount };
enum class NormalMapMode : uint32_t { CUDAPT_NORMAL_MAP_MODES(CUDAPT_MODE_ENUM) kCount };
enum class TangentMode : uint32_t { CUDAPT_TANGENT_MODES(CUDAPT_MODE_ENUM) kCount };
enum class RotateMode : uint32_t { CUDAPT_ROTATE_MODES(CUDAPT_MODE_ENUM) kCount };
enum class RotateDirection : uint32_t { CUDAPT_ROTATE_DIRECTIONS(CUDAPT_MODE_ENUM) kCount };
enum class TransformType : uint32_t { CUDAPT_TRANSFORM_TYPES(CUDAPT_MODE_ENUM) kCount };
enum class TransformSpace : uint32_t { CUDAPT_TRANSFORM_SPACES(CUDAPT_MODE_ENUM) kCount };
enum class BumpPoint : uint32_t { CUDAPT_BUMP_POINTS(CUDAPT_MODE_ENUM) kCount };
enum class BumpMode : uint32_t { CUDAPT_BUMP_MODES(CUDAPT_MODE_ENUM) kCount };
enum class ProjectionMode : uint32_t { CUDAPT_PROJECTION_MODES(CUDAPT_MODE_ENUM) kCount };
enum class ImageProjection : uint32_t { CUDAPT_IMAGE_PROJECTIONS(CUDAPT_MODE_ENUM) kCount };

// Flags (the parameter word's second byte); which apply depends on the op.
enum ShaderFlags : uint32_t {
  kFlagClampFactor = 1u << 0,   // mix: the factor to [0, 1]
  kFlagClampResult = 1u << 1,   // math, mix, map range: the result to [0, 1]
  kFlagNonUniform = 1u << 2,    // mix_vector: a factor per component
  kFlagClosest = 1u << 3,       // image: no filtering
  kFlagInterpolate = 1u << 4,   // ramp, curves: linear between table entries (else constant steps)
  kFlagMultiscatter = 1u << 5,  // GGX closures: multiple-scattering compensation
  kFlagExtrapolate = 1u << 6,   // curves: extend the end slopes beyond [0, 1]
  kFlagNormalize = 1u << 7,     // noise: fBm scaled to [0, 1]
};

constexpr uint32_t kOperandConstant = 0x80000000u;
constexpr uint32_t kOperandNone = 0xffffffffu;
constexpr uint32_t kShaderRegisters = 32;  // vec4 each; the compiler allocates within this
constexpr uint32_t kNoProgram = 0xffffffffu;

struct ShaderOpInfo {
  const char* name;
  uint32_t inputs, outputs;
};

#define CUDAPT_SHADER_INFO(e, name, in, out) ShaderOpInfo{name, in, out},
CUDAPT_HD inline ShaderOpInfo shader_op_info(ShaderOp op) {
  const ShaderOpInfo table[] = {CUDAPT_SHADER_OPS(CUDAPT_SHADER_INFO)};
  return table[uint32_t(op)];
}
#undef CUDAPT_SHADER_INFO

// The instructions that sample one of the scene's textures (named by the parameter word's table field).
CUDAPT_HD inline bool samples_texture(ShaderOp op) {
  return op == ShaderOp::kImage || op == ShaderOp::kImageBox || op == ShaderOp::kEnvironment;
}

CUDAPT_HD inline uint32_t instruction_words(uint32_t header) { return 2u + ((header >> 16) & 0xffu) + (header >> 24); }

// The parameter word's fields.
CUDAPT_HD inline uint32_t param_mode(uint32_t p) { return p & 0xffu; }
CUDAPT_HD inline uint32_t param_flags(uint32_t p) { return (p >> 8) & 0xffu; }
CUDAPT_HD inline uint32_t param_table(uint32_t p) { return p >> 16; }  // texture, attribute, table size, variant

// Every program of a scene, concatenated: materials and the world name their word range.
struct ShaderProgramsView {
  const uint32_t* code;
  const vec4* constants;
  uint32_t code_size;
  uint32_t constant_count;
};

}  // namespace cudapt
