// Runs a shader program (program.h) at a shading point and yields its closure set: the one
// interpreter of both backends. Programs are validated when the scene is built (Scene::add_material:
// ops, operand counts, registers, constants, textures and tables in range), so nothing is checked here.
#pragma once
#include "../closures.h"
#include "color.h"
#include "input_nodes.h"
#include "noise.h"
#include "pattern_nodes.h"
#include "voronoi.h"
#include "texture_nodes.h"

namespace cudapt {

namespace shader_detail {

// A closure's model with white colours; the rest zero or Material's own defaults (no textures).
CUDAPT_HD inline Material closure_material(MaterialKind kind, uint32_t param) {
  Material m{};
  m.kind = kind;
  m.base_color = m.specular_color = vec3(1.0f);
  m.ior = 1.5f;
  m.flags = (param_flags(param) & kFlagMultiscatter) ? 0u : uint32_t(kMaterialSingleScatter);
  return m;
}

// The closure inputs' ranges. NaN, which a program can compute (0 / 0, a log of a negative), takes the
// range's low end, as Cycles' saturate does: glm's clamp and max let it through, and a NaN roughness
// would index the energy tables with it.
CUDAPT_HD inline float unit(float v) { return clamp_or_low(v, 0.0f, 1.0f); }
CUDAPT_HD inline float at_least(float v, float lo) { return v > lo ? v : lo; }
CUDAPT_HD inline float ior_input(float v, float lo) { return clamp_or_low(v, lo, 1e6f); }  // inf: NaN Fresnel
CUDAPT_HD inline vec3 clamp_color(vec3 c) { return vec3(at_least(c.x, 0.0f), at_least(c.y, 0.0f), at_least(c.z, 0.0f)); }
// A colour that acts as a reflectance at normal incidence (a metal's, a glossy lobe's): in [0, 1], where
// the multiple-scattering terms stay positive.
CUDAPT_HD inline vec3 reflectance(vec3 c) { return vec3(unit(c.x), unit(c.y), unit(c.z)); }

// Subsurface scattering's inputs in Blender 5.0's ranges: a weight below 1e-5 is none, the radius (times
// the scale) is not negative, the entry's IOR is in [1.01, 3.8], the anisotropy in [0, 0.9], and the skin
// method enters at roughness 1.
CUDAPT_HD inline Subsurface subsurface_input(uint32_t mode, float weight, vec3 radius, float scale, float ior,
                                             float alpha, float anisotropy) {
  Subsurface ss;
  ss.method = mode == uint32_t(SubsurfaceMethod::kRandomWalkSkin) ? SubsurfaceMethod::kRandomWalkSkin
                                                                   : SubsurfaceMethod::kRandomWalk;
  ss.weight = weight > 1e-5f ? weight : 0.0f;
  ss.radius = clamp_color(radius * scale);
  ss.entry_ior = glm::min(ior_input(ior, 1.01f), 3.8f);
  ss.entry_alpha = ss.method == SubsurfaceMethod::kRandomWalkSkin ? 1.0f : alpha;
  ss.anisotropy = clamp_or_low(anisotropy, 0.0f, 0.9f);
  return ss;
}

// A bent normal (a normal map) can mirror the viewing direction below the surface, where a glossy lobe
// would reflect nothing. As Cycles does (its bump map correction, on by default), such a normal is
// tilted towards the true normal ng, in the plane they span, just until the mirrored direction leaves
// the surface at a small angle t: with z along ng and x the normal's tangential direction, the tilted
// normal (sqrt(1 - z^2), z) solves 2 (n . i) n_z - i_z = t, a quadratic in z^2.
CUDAPT_HD inline vec3 valid_reflection_normal(vec3 ng, vec3 i, vec3 n) {
  float iz = glm::dot(i, ng);
  float t = glm::min(0.9f * iz, 0.01f);
  vec3 r = 2.0f * glm::dot(n, i) * n - i;
  if (glm::dot(ng, r) >= t) return n;
  vec3 x = n - glm::dot(n, ng) * ng;
  float x_length = glm::length(x);
  x = x_length > 0.0f ? x / x_length : n;
  float ix = glm::dot(i, x);
  float a = ix * ix + iz * iz, b = 2.0f * (a + iz * t), c = (t + iz) * (t + iz);
  float root = glm::sqrt(glm::max(b * b - 4.0f * a * c, 0.0f));
  float z2 = 0.25f * (ix < 0.0f ? b + root : b - root) / a;  // the root of the unsquared equation
  return glm::sqrt(glm::max(1.0f - z2, 0.0f)) * x + glm::sqrt(glm::max(z2, 0.0f)) * ng;
}

}  // namespace shader_detail

// begin, end: the program's word range in scene.programs.code; regs: kShaderRegisters of scratch.
CUDAPT_HD inline void eval_program(const SceneView& scene, uint32_t begin, uint32_t end, const ShaderGlobals& g,
                                   ClosureSet& set, vec4* regs) {
  using namespace shader_detail;
  clear_closures(set);
  ShaderGlobals at = g;  // the point the inputs read: moved by bump_point instructions
  const uint32_t* code = scene.programs.code;
  const vec4* constants = scene.programs.constants;
  for (uint32_t pc = begin; pc < end;) {
    const uint32_t header = code[pc], param = code[pc + 1];
    const uint32_t n_in = (header >> 16) & 0xffu, n_out = header >> 24;
    const uint32_t* ins = code + pc + 2;
    const uint32_t* outs = ins + n_in;
    pc += 2 + n_in + n_out;
    auto in = [&](uint32_t k) -> vec4 {
      uint32_t o = ins[k];
      if (o == kOperandNone) return vec4(0.0f);
      return (o & kOperandConstant) ? constants[o & ~kOperandConstant] : regs[o];
    };
    auto f = [&](uint32_t k) { return in(k).x; };
    auto v = [&](uint32_t k) { return vec3(in(k)); };
    auto out = [&](uint32_t k, vec4 value) {
      if (outs[k] != kOperandNone) regs[outs[k]] = value;
    };
    auto out3 = [&](uint32_t k, vec3 value) { out(k, vec4(value, 0.0f)); };
    auto out1 = [&](uint32_t k, float value) { out(k, vec4(value, value, value, 0.0f)); };
    const uint32_t mode = param_mode(param), flags = param_flags(param);
    switch (ShaderOp(header & 0xffffu)) {
      case ShaderOp::kMath: {
        float r = math_node(MathMode(mode), f(0), f(1), f(2));
        out1(0, (flags & kFlagClampResult) ? unit(r) : r);
        break;
      }
      case ShaderOp::kVectorMath: {
        vec3 vector;
        float value;
        vector_math_node(VectorMathMode(mode), v(0), v(1), v(2), f(3), vector, value);
        out3(0, vector);
        out1(1, value);
        break;
      }
      case ShaderOp::kMixFloat: {
        float t = (flags & kFlagClampFactor) ? unit(f(0)) : f(0);
        float r = t == 1.0f ? f(2) : (1.0f - t) * f(1) + t * f(2);
        out1(0, (flags & kFlagClampResult) ? unit(r) : r);
        break;
      }
      case ShaderOp::kMixVector: {
        vec3 t = (flags & kFlagNonUniform) ? v(0) : vec3(f(0));
        if (flags & kFlagClampFactor) t = glm::clamp(t, vec3(0.0f), vec3(1.0f));
        out3(0, (vec3(1.0f) - t) * v(1) + t * v(2));
        break;
      }
      case ShaderOp::kMixColor: {
        float t = (flags & kFlagClampFactor) ? unit(f(0)) : f(0);
        vec3 r = blend_colors(BlendMode(mode), t, v(1), v(2));
        out3(0, (flags & kFlagClampResult) ? glm::clamp(r, vec3(0.0f), vec3(1.0f)) : r);
        break;
      }
      case ShaderOp::kMapRange:
        out1(0, map_range_node(MapRangeMode(mode), flags & kFlagClampResult, f(0), f(1), f(2), f(3), f(4), f(5)));
        break;
      case ShaderOp::kMapRangeVector: {  // each component as Map Range maps a float
        vec3 r;
        for (int c = 0; c < 3; ++c)
          r[c] = map_range_node(MapRangeMode(mode), flags & kFlagClampResult, v(0)[c], v(1)[c], v(2)[c], v(3)[c], v(4)[c],
                                v(5)[c]);
        out3(0, r);
        break;
      }
      case ShaderOp::kClamp: out1(0, clamp_node(ClampMode(mode), f(0), f(1), f(2))); break;
      case ShaderOp::kInvert: {
        vec3 c = v(1);
        out3(0, glm::mix(c, vec3(1.0f) - c, f(0)));
        break;
      }
      case ShaderOp::kGamma: {
        vec3 c = v(0);
        float gamma = f(1);
        if (gamma == 0.0f) {
          c = vec3(1.0f);
        } else {
          for (int i = 0; i < 3; ++i)
            if (c[i] > 0.0f) c[i] = glm::pow(c[i], gamma);
        }
        out3(0, c);
        break;
      }
      case ShaderOp::kBrightContrast: {
        float contrast = f(2);
        out3(0, glm::max((1.0f + contrast) * v(0) + vec3(f(1) - contrast * 0.5f), vec3(0.0f)));
        break;
      }
      case ShaderOp::kHueSaturation: {
        vec3 color = v(4), hsv = rgb_to_hsv(color);
        hsv.x = fract(hsv.x + f(0) + 0.5f);
        hsv.y = unit(hsv.y * f(1));
        hsv.z *= f(2);
        float t = f(3);
        out3(0, glm::max(t * hsv_to_rgb(hsv) + (1.0f - t) * color, vec3(0.0f)));
        break;
      }
      case ShaderOp::kRgbToBw: out1(0, color_luminance(v(0))); break;
      case ShaderOp::kSeparateColor: {
        vec3 c = v(0);
        if (ColorMode(mode) == ColorMode::kHsv) c = rgb_to_hsv(c);
        if (ColorMode(mode) == ColorMode::kHsl) c = rgb_to_hsl(c);
        out1(0, c.x);
        out1(1, c.y);
        out1(2, c.z);
        break;
      }
      case ShaderOp::kCombineColor: {
        vec3 c(f(0), f(1), f(2));
        if (ColorMode(mode) == ColorMode::kHsv) c = hsv_to_rgb(c);
        if (ColorMode(mode) == ColorMode::kHsl) c = hsl_to_rgb(c);
        out3(0, c);
        break;
      }
      case ShaderOp::kSeparateXyz: {
        vec3 c = v(0);
        out1(0, c.x);
        out1(1, c.y);
        out1(2, c.z);
        break;
      }
      case ShaderOp::kCombineXyz: out3(0, vec3(f(0), f(1), f(2))); break;
      case ShaderOp::kRamp: {
        vec4 c = table_lookup(constants + (ins[1] & ~kOperandConstant), param_table(param), f(0),
                              flags & kFlagInterpolate, false);
        out(0, vec4(vec3(c), 0.0f));
        out1(1, c.w);
        break;
      }
      case ShaderOp::kCurves: {
        // Each channel through its own curve (the combined curve is baked in); the range maps the
        // input onto the table's [0, 1].
        vec3 color = v(1);
        vec4 range = in(2);
        const vec4* table = constants + (ins[3] & ~kOperandConstant);
        vec3 rel = (color - vec3(range.x)) / (range.y - range.x);
        bool extrapolate = flags & kFlagExtrapolate;
        uint32_t n = param_table(param);
        vec3 mapped(table_lookup(table, n, rel.x, true, extrapolate).x, table_lookup(table, n, rel.y, true, extrapolate).y,
                    table_lookup(table, n, rel.z, true, extrapolate).z);
        out3(0, glm::mix(color, mapped, f(0)));
        break;
      }
      case ShaderOp::kChecker: {
        float fac = checker_node(v(0) * f(3));
        out3(0, fac == 1.0f ? v(1) : v(2));
        out1(1, fac);
        break;
      }
      case ShaderOp::kGradient: {
        float fac = gradient_node(GradientMode(mode), v(0));
        out1(0, fac);
        out1(1, fac);
        break;
      }
      case ShaderOp::kNoise: {  // Vector, W, Scale, Detail, Roughness, Lacunarity, Offset, Gain, Distortion
        int n = int(mode) + 1;
        float scale = f(2), fac;
        vec3 color;
        noise_texture(NoiseType(param_table(param)), n, noise_point(v(0) * scale, f(1) * scale, n), f(3), f(4), f(5),
                      f(6), f(7), f(8), flags & kFlagNormalize, fac, color);
        out1(0, fac);
        out3(1, color);
        break;
      }
      case ShaderOp::kVoronoi: {  // Vector, W, Scale, Detail, Roughness, Lacunarity, Smoothness, Exponent, Randomness
        uint32_t variant = param_table(param);
        VoronoiParams vp{};
        vp.dims = int(mode) + 1;
        vp.detail = f(3), vp.roughness = f(4), vp.lacunarity = f(5), vp.smoothness = f(6), vp.exponent = f(7);
        vp.randomness = f(8);
        vp.normalize = flags & kFlagNormalize;
        vp.feature = VoronoiFeature(variant / uint32_t(VoronoiMetric::kCount));
        vp.metric = VoronoiMetric(variant % uint32_t(VoronoiMetric::kCount));
        float scale = f(2), radius;
        // 1D reads W; its Position output carries W in x (the compiler gives it as the node's W).
        VoronoiResult r = voronoi_texture(vp, (vp.dims == 1 ? vec3(f(1), 0.0f, 0.0f) : v(0)) * scale, scale, radius);
        out1(0, r.distance);
        out3(1, r.color);
        out3(2, r.position);
        out1(3, radius);
        break;
      }
      case ShaderOp::kWave: {  // Vector, Scale, Distortion, Detail, Detail Scale, Detail Roughness, Phase Offset
        float fac = wave_texture(WaveType(param_table(param)), WaveProfile(mode), v(0) * f(1), f(2), f(3), f(4), f(5),
                                 f(6));
        out3(0, vec3(fac));
        out1(1, fac);
        break;
      }
      case ShaderOp::kBrick: {  // Vector, Color1, Color2, Mortar, Scale, Mortar Size, Mortar Smooth, Bias,
                                // Brick Width, Row Height, then the node's offset, its frequency, squash, its frequency
        vec2 t = brick_texture(v(0) * f(4), f(5), f(6), f(7), f(8), f(9), f(10), glm::clamp(to_int(f(11)), 0, 99),
                               f(12), glm::clamp(to_int(f(13)), 0, 99));
        vec3 brick = t.y != 1.0f ? (1.0f - t.x) * v(1) + t.x * v(2) : v(1);
        out3(0, brick * (1.0f - t.y) + v(3) * t.y);
        out1(1, t.y);
        break;
      }
      case ShaderOp::kMagic: {  // Vector, Scale, Distortion; the mode is the turbulence depth
        vec3 c = magic_texture(v(0), f(1), mode, f(2));
        out3(0, c);
        out1(1, (c.x + c.y + c.z) * (1.0f / 3.0f));
        break;
      }
      case ShaderOp::kWhiteNoise: {
        int n = int(mode) + 1;
        float value;
        vec3 color;
        white_noise_texture(n, noise_point(v(0), f(1), n), value, color);
        out1(0, value);
        out3(1, color);
        break;
      }
      case ShaderOp::kImage: {
        const TextureView& t = scene.textures[param_table(param)];
        vec2 uv = vec2(v(0));
        vec4 c = (flags & kFlagClosest) ? sample_texture_closest(t, uv) : sample_texture(t, uv);
        out3(0, vec3(c));
        out1(1, c.w);
        break;
      }
      case ShaderOp::kImageProjection:
        out3(0, image_projection(ImageProjection(mode), v(0)));
        break;
      case ShaderOp::kImageBox: {
        const TextureView& t = scene.textures[param_table(param)];
        vec3 co = v(0), n = tex_coord_node(at, 1);  // the object-space normal picks the faces
        vec3 w = box_projection_weights(n, unit(f(1)));
        // Each face's image is laid so that none is seen mirrored.
        const vec2 uvs[3] = {vec2(n.x < 0.0f ? 1.0f - co.y : co.y, co.z), vec2(n.y > 0.0f ? 1.0f - co.x : co.x, co.z),
                             vec2(n.z > 0.0f ? 1.0f - co.y : co.y, co.x)};
        vec4 c(0.0f);
        for (int k = 0; k < 3; ++k)
          if (w[k] > 0.0f)
            c += w[k] * ((flags & kFlagClosest) ? sample_texture_closest(t, uvs[k]) : sample_texture(t, uvs[k]));
        out3(0, vec3(c));
        out1(1, c.w);
        break;
      }
      case ShaderOp::kEnvironment: {
        const TextureView& t = scene.textures[param_table(param)];
        out3(0, vec3(sample_texture(t, environment_node_uv(ProjectionMode(mode), v(0)))));
        break;
      }
      case ShaderOp::kTexCoord:
        for (uint32_t k = 0; k < 7; ++k)
          if (outs[k] != kOperandNone) out3(k, tex_coord_node(at, k));
        break;
      case ShaderOp::kGeometry:
        for (uint32_t k = 0; k < 6; ++k)
          if (outs[k] != kOperandNone) out3(k, geometry_node(at, k));
        break;
      case ShaderOp::kFresnel: out1(0, fresnel_node(g, f(0), normal_or_default(g, v(1)))); break;
      case ShaderOp::kLayerWeight: {
        float fresnel, facing;
        layer_weight_node(g, f(0), normal_or_default(g, v(1)), fresnel, facing);
        out1(0, fresnel);
        out1(1, facing);
        break;
      }
      case ShaderOp::kMapping: out3(0, mapping_node(MappingMode(mode), v(0), v(1), v(2), v(3))); break;
      case ShaderOp::kVectorTransform: {
        uint32_t spaces = param_table(param), n = uint32_t(TransformSpace::kCount);
        out3(0, vector_transform_node(at, TransformType(mode), TransformSpace(spaces / n), TransformSpace(spaces % n),
                                      v(0)));
        break;
      }
      case ShaderOp::kVectorRotate:  // Vector, Center, Axis, Angle, Rotation
        out3(0, vector_rotate_node(RotateMode(mode), RotateDirection(param_table(param)) == RotateDirection::kInverse,
                                   v(0), v(1), v(2), f(3), v(4)));
        break;
      case ShaderOp::kNormalMap: out3(0, normal_map_node(g, NormalMapMode(mode), f(0), v(1))); break;
      case ShaderOp::kBumpPoint: at = bump_neighbour(g, BumpPoint(mode), f(0)); break;
      case ShaderOp::kBump:  // Strength, Distance, Filter Width, the three heights, Normal
        out3(0, bump_node(g, f(0), f(1), f(2), f(3), f(4), f(5), normal_or_default(g, v(6)),
                       BumpMode(mode) == BumpMode::kInverted));
        break;
      case ShaderOp::kLightPath: {
        float r[kLightPathOutputs];
        light_path_node(g, r);
        for (uint32_t k = 0; k < kLightPathOutputs; ++k) out1(k, r[k]);
        break;
      }
      case ShaderOp::kTangent: out3(0, tangent_node(g, TangentMode(mode))); break;
      case ShaderOp::kObjectInfo: {  // Location, Color, Alpha, Object Index, Random
        InstanceInfo info = g.info ? *g.info : InstanceInfo{};
        vec3 location = g.instance ? vec3(g.instance->to_render.rows[0].w, g.instance->to_render.rows[1].w,
                                          g.instance->to_render.rows[2].w) + g.world_offset
                                   : vec3(0.0f);
        out3(0, location);
        out3(1, vec3(info.color));
        out1(2, info.color.w);
        out1(3, info.pass_index);
        out1(4, info.random);
        break;
      }
      case ShaderOp::kAttribute: {  // Color (or Vector), Fac, Alpha
        vec4 a = attribute_node(at, param_table(param));
        out3(0, vec3(a));
        out1(1, (a.x + a.y + a.z) * (1.0f / 3.0f));
        out1(2, a.w);
        break;
      }
      case ShaderOp::kEmission: {
        vec3 w = clamp_color(v(0));
        set.emission += w * clamp_color(v(1)) * at_least(f(2), 0.0f);
        break;
      }
      case ShaderOp::kCoat: {
        // Principled's Coat: a dielectric GGX layer over the rest, which gets what the coat does not
        // reflect towards the viewer, tinted by Beer's law along the refracted view ray (as Cycles).
        float w = f(0), cw = at_least(f(1), 0.0f), ior = ior_input(f(3), 1.0001f);
        vec3 attenuation(1.0f);
        if (w > 0.0f && cw > 1e-5f) {
          vec3 n = closure_normal(g, v(5));
          if (n != g.normal) n = valid_reflection_normal(g.true_normal, g.incoming, n);
          Material coat = closure_material(MaterialKind::kPrincipled, param);
          coat.base_color = vec3(0.0f);
          coat.roughness = unit(f(2));
          coat.ior = ior;
          float cos_i = glm::clamp(glm::dot(g.incoming, n), 0.0f, 1.0f);
          SpecularLayer layer = specular_layer(cos_i, coat.roughness, ior, vec3(1.0f), FresnelModel::kExact,
                                               !(coat.flags & kMaterialSingleScatter));
          attenuation = vec3(unit(1.0f - cw * layer.albedo.x));
          vec3 tint = clamp_color(v(4));
          if (tint != vec3(1.0f)) {
            float cos_t = glm::sqrt(glm::max(1.0f - (1.0f - cos_i * cos_i) / (ior * ior), 0.0f));
            vec3 absorbed = glm::pow(tint, vec3(1.0f / glm::max(cos_t, 1e-4f)));
            attenuation *= vec3(1.0f) + cw * (absorbed - vec3(1.0f));
          }
          if (Closure* c = add_closure(set, w * cw)) {
            c->kind = ClosureKind::kBsdf;
            c->material = coat;
            c->weight = vec3(w * cw);
            c->normal = n;
          }
        }
        out3(0, attenuation);
        break;
      }
      case ShaderOp::kSheen: {
        // The Sheen BSDF (Weight, Color as the tint, Roughness, Normal), and Principled's sheen layer over
        // the rest, which gets what the sheen does not reflect towards the viewer (Cycles: 1 - the
        // largest channel of its albedo, the layer's weight and tint included).
        vec3 tinted = at_least(f(1), 0.0f) * clamp_color(v(3)), w = clamp_color(v(0)) * tinted;
        vec3 attenuation(1.0f);
        if (max_component(w) > 0.0f) {
          vec3 n = closure_normal(g, v(4));
          float roughness = clamp_or_low(f(2), 1e-3f, 1.0f);  // as Cycles clamps it
          float albedo = sheen_albedo(glm::clamp(glm::dot(g.incoming, n), 0.0f, 1.0f), roughness);
          attenuation = vec3(unit(1.0f - max_component(tinted) * albedo));
          if (Closure* c = add_closure(set, average(w) * albedo)) {
            c->kind = ClosureKind::kSheen;
            c->material = closure_material(MaterialKind::kDiffuse, param);
            c->material.roughness = roughness;
            c->weight = w;
            c->normal = n;
          }
        }
        out3(0, attenuation);
        break;
      }
      default: {  // the closures: the weight (a float, or a colour under a coat) first, then the node's inputs
        vec3 wc = clamp_color(v(0));
        float w = glm::max(wc.x, glm::max(wc.y, wc.z));
        if (!(w > 0.0f)) break;
        Closure* c = add_closure(set, average(wc));
        if (!c) break;
        c->weight = wc;
        c->kind = ClosureKind::kBsdf;
        uint32_t normal_input = 0, anisotropy_input = 0;  // anisotropy, then its rotation and the tangent
        bool glossy_anisotropy = false;                   // the Glossy BSDF's mapping, not Principled's
        switch (ShaderOp(header & 0xffffu)) {
          case ShaderOp::kPrincipled:
            c->material = closure_material(MaterialKind::kPrincipled, param);
            c->material.base_color = reflectance(v(1));
            c->material.metallic = unit(f(2));
            c->material.roughness = unit(f(3));
            c->material.ior = ior_input(f(4), 1.0001f);
            c->material.transmission = unit(f(5));
            c->material.specular_color = clamp_color(v(6));  // Specular Tint
            c->material.diffuse_roughness = unit(f(7));
            normal_input = 8;
            anisotropy_input = 9;
            c->material.thin_film.thickness = at_least(f(12), 0.0f);  // nm; Cycles' cutoff makes 0.1 none
            c->material.thin_film.ior = ior_input(f(13), 1e-5f);
            // Random Walk enters through the specular layer's own IOR and roughness, the skin method
            // through Subsurface IOR.
            c->material.subsurface = subsurface_input(
                mode, unit(f(14)), v(15), f(16), mode == uint32_t(SubsurfaceMethod::kRandomWalkSkin) ? f(17) : c->material.ior,
                c->material.roughness * c->material.roughness, f(18));
            break;
          case ShaderOp::kSubsurface:  // the Subsurface Scattering node: all of its colour enters
            c->material = closure_material(MaterialKind::kDiffuse, param);
            c->material.base_color = reflectance(v(1));
            c->material.subsurface = subsurface_input(mode, 1.0f, v(3), f(2), f(4), unit(f(5)), f(6));
            normal_input = 7;
            break;
          case ShaderOp::kDiffuse:
            c->material = closure_material(MaterialKind::kDiffuse, param);
            c->material.base_color = clamp_color(v(1));
            normal_input = 2;
            break;
          case ShaderOp::kGlossy:
            c->material = closure_material(MaterialKind::kMirror, param);
            c->material.specular_color = c->material.base_color = reflectance(v(1));
            c->material.roughness = unit(f(2));
            normal_input = 3;
            anisotropy_input = 4;
            glossy_anisotropy = true;
            break;
          case ShaderOp::kGlass:
            c->material = closure_material(MaterialKind::kDielectric, param);
            c->material.base_color = clamp_color(v(1));
            c->material.roughness = unit(f(2));
            c->material.ior = ior_input(f(3), 1e-4f);
            normal_input = 4;
            break;
          case ShaderOp::kOrenNayar:
            c->kind = ClosureKind::kOrenNayar;
            c->material = closure_material(MaterialKind::kDiffuse, param);
            c->material.base_color = clamp_color(v(1));
            c->material.roughness = unit(f(2));
            c->weight *= c->material.base_color;
            normal_input = 3;
            break;
          case ShaderOp::kTransparent:
            c->kind = ClosureKind::kTransparent;
            c->weight *= clamp_color(v(1));
            break;
          case ShaderOp::kTranslucent:
            c->kind = ClosureKind::kTranslucent;
            c->weight *= clamp_color(v(1));
            normal_input = 2;
            break;
          default: break;
        }
        vec3 n = normal_input ? closure_normal(g, v(normal_input)) : g.normal;
        bool glossy = c->kind == ClosureKind::kBsdf && c->material.kind != MaterialKind::kDiffuse;
        if (anisotropy_input) {
          float anisotropy = f(anisotropy_input);
          c->material.aspect = glossy_anisotropy ? glossy_aspect(anisotropy) : principled_aspect(anisotropy);
          if (!(c->material.aspect > 0.0f)) c->material.aspect = 1.0f;  // NaN
          // The tangent turned about the closure's normal by the rotation (a fraction of a turn), as Cycles;
          // a NaN or absurdly large rotation leaves it as it is.
          vec3 tangent = v(anisotropy_input + 2);
          float turn = f(anisotropy_input + 1);
          if (c->material.aspect != 1.0f && is_finite(tangent))
            c->tangent = turn != 0.0f && glm::abs(turn) < 1e6f ? rotate_about(tangent, n, turn * 2.0f * kPi) : tangent;
        }
        if (glossy && n != g.normal) n = valid_reflection_normal(g.true_normal, g.incoming, n);
        c->normal = n;
        break;
      }
    }
  }
}

}  // namespace cudapt
