// Rays meeting lamps. Lamps are not in the BVH and block nothing (as in Cycles): a camera or BSDF ray
// that passes a lamp before its hit picks up the lamp's radiance and goes on. A lamp with a size is so
// found by BSDF sampling too, and weighted against light sampling (a rough or sharp mirror shows an
// area light; with NEE off such lamps still light the scene). Points of radius 0 and suns of angle 0
// are reached by light sampling only.
#pragma once
#include "light.h"
#include "sampling.h"

namespace cudapt {

CUDAPT_HD inline bool lamp_is_hittable(const Light& l) {
  switch (l.kind) {
    case LightKind::kPoint:
    case LightKind::kSpot: return l.radius > 0.0f;
    case LightKind::kSun: return l.sun_one_minus_cos > 0.0f;
    case LightKind::kRectangle:
    case LightKind::kEllipse: return l.area > 0.0f;
    default: return false;
  }
}

// Where the ray from p along the unit direction d meets lamp l between t_min and t_max: the radiance it
// sees there and the solid-angle pdf (selection excluded) with which sample_light picks that direction
// from p. The sun is met only by rays that escape (t_max infinite).
CUDAPT_HD inline bool intersect_lamp(const Light& l, vec3 p, vec3 d, float t_min, float t_max, vec3& radiance,
                                     float& pdf) {
  switch (l.kind) {
    case LightKind::kRectangle:
    case LightKind::kEllipse: {
      float cos_light = -glm::dot(d, l.direction);
      if (!(cos_light > 0.0f) || !(l.area > 0.0f)) return false;  // one-sided: seen from its front only
      float t = glm::dot(p - l.position, l.direction) / cos_light;
      if (!(t > t_min && t < t_max)) return false;
      // Coordinates along the (possibly sheared) axes: q = a axis_u + b axis_v.
      vec3 q = p + t * d - l.position;
      vec3 n = glm::cross(l.axis_u, l.axis_v);
      float inv = 1.0f / glm::dot(n, n);
      float a = glm::dot(glm::cross(q, l.axis_v), n) * inv, b = glm::dot(glm::cross(l.axis_u, q), n) * inv;
      bool inside = l.kind == LightKind::kRectangle ? glm::abs(a) <= 1.0f && glm::abs(b) <= 1.0f
                                                    : a * a + b * b <= 1.0f;
      if (!inside) return false;
      radiance = l.radiance;
      pdf = t * t / (cos_light * l.area);
      return true;
    }
    case LightKind::kPoint:
    case LightKind::kSpot: {
      PointLightView v;
      if (!(l.radius > 0.0f) || !view_point_light(l, p, v)) return false;
      float d2 = v.d2, r2 = l.radius * l.radius;
      if (l.flags & kLightSoftFalloff) {
        // The disk facing this receiver, the one sample_point_light samples from p.
        float cos_light = -glm::dot(d, v.light_n);
        if (!(cos_light > 0.0f)) return false;
        float t = v.distance / cos_light;
        if (!(t > t_min && t < t_max)) return false;
        vec3 q = p + t * d - l.position;
        if (glm::dot(q, q) > r2) return false;
        pdf = t * t / (cos_light * kPi * r2);
      } else {
        if (d2 <= r2) return false;  // inside a sphere light
        float b = glm::dot(p - l.position, d), disc = b * b - (d2 - r2);
        if (!(disc >= 0.0f)) return false;
        float t = -b - glm::sqrt(disc);
        if (!(t > t_min && t < t_max)) return false;
        pdf = 1.0f / (2.0f * kPi * cone_one_minus_cos(r2, d2));
      }
      radiance = l.radiance * v.attenuation;
      return true;
    }
    case LightKind::kSun: {
      if (t_max < kInfinity || !(l.sun_one_minus_cos > 0.0f)) return false;
      if (1.0f - glm::dot(d, l.direction) > l.sun_one_minus_cos) return false;
      radiance = l.radiance;
      pdf = 1.0f / (2.0f * kPi * l.sun_one_minus_cos);
      return true;
    }
    default: return false;
  }
}

}  // namespace cudapt
