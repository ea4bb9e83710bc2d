// Ray-primitive intersection in object space: the watertight triangle test (Woop, Benthin & Wald
// 2013, in the form of pbrt-v4), the unit sphere, the unit cube, the unit quad and ray-box slabs.
// Unit primitives follow the seed's scene format: sphere of diameter 1, cube [-0.5, 0.5]^3, quad
// [-0.5, 0.5]^2 in the z = 0 plane facing +z.
#pragma once
#include "math.h"
#include "ray.h"

namespace cudapt {

struct TriangleHit {
  float t;
  float b0, b1, b2;
};

// Returns true and fills hit when the ray meets triangle (p0, p1, p2) at 0 < t < tmax. Edges shared by
// two triangles are never missed by both, and never hit by both.
CUDAPT_HD inline bool intersect_triangle(vec3 o, vec3 d, float tmax, vec3 p0, vec3 p1, vec3 p2,
                                         TriangleHit& hit) {
  // Translate to the ray origin and permute so that the ray's largest component is z.
  vec3 a0 = p0 - o, a1 = p1 - o, a2 = p2 - o;
  vec3 ad = glm::abs(d);
  int kz = ad.x > ad.y ? (ad.x > ad.z ? 0 : 2) : (ad.y > ad.z ? 1 : 2);
  int kx = kz == 2 ? 0 : kz + 1;
  int ky = kx == 2 ? 0 : kx + 1;
  vec3 dp(d[kx], d[ky], d[kz]);
  a0 = vec3(a0[kx], a0[ky], a0[kz]);
  a1 = vec3(a1[kx], a1[ky], a1[kz]);
  a2 = vec3(a2[kx], a2[ky], a2[kz]);
  // Shear so that the ray runs along +z.
  float sx = -dp.x / dp.z, sy = -dp.y / dp.z, sz = 1.0f / dp.z;
  a0.x += sx * a0.z;
  a0.y += sy * a0.z;
  a1.x += sx * a1.z;
  a1.y += sy * a1.z;
  a2.x += sx * a2.z;
  a2.y += sy * a2.z;
  // Edge functions; recomputed in double when one is exactly zero (the edge case the test exists for).
  float e0 = a1.x * a2.y - a1.y * a2.x;
  float e1 = a2.x * a0.y - a2.y * a0.x;
  float e2 = a0.x * a1.y - a0.y * a1.x;
  if (e0 == 0.0f || e1 == 0.0f || e2 == 0.0f) {
    e0 = float(double(a1.x) * double(a2.y) - double(a1.y) * double(a2.x));
    e1 = float(double(a2.x) * double(a0.y) - double(a2.y) * double(a0.x));
    e2 = float(double(a0.x) * double(a1.y) - double(a0.y) * double(a1.x));
  }
  if ((e0 < 0.0f || e1 < 0.0f || e2 < 0.0f) && (e0 > 0.0f || e1 > 0.0f || e2 > 0.0f)) return false;
  float det = e0 + e1 + e2;
  if (det == 0.0f) return false;
  a0.z *= sz;
  a1.z *= sz;
  a2.z *= sz;
  float t_scaled = e0 * a0.z + e1 * a1.z + e2 * a2.z;
  if (det < 0.0f && (t_scaled >= 0.0f || t_scaled < tmax * det)) return false;
  if (det > 0.0f && (t_scaled <= 0.0f || t_scaled > tmax * det)) return false;
  float inv_det = 1.0f / det;
  float t = t_scaled * inv_det;
  // Reject hits whose t is not safely above zero given the rounding error of the computation.
  float max_z = max_component(glm::abs(vec3(a0.z, a1.z, a2.z)));
  float delta_z = gamma_bound(3) * max_z;
  float max_x = max_component(glm::abs(vec3(a0.x, a1.x, a2.x)));
  float max_y = max_component(glm::abs(vec3(a0.y, a1.y, a2.y)));
  float delta_x = gamma_bound(5) * (max_x + max_z);
  float delta_y = gamma_bound(5) * (max_y + max_z);
  float delta_e = 2.0f * (gamma_bound(2) * max_x * max_y + delta_y * max_x + delta_x * max_y);
  float max_e = max_component(glm::abs(vec3(e0, e1, e2)));
  float delta_t = 3.0f * (gamma_bound(3) * max_e * max_z + delta_e * max_z + delta_z * max_e) *
                  glm::abs(inv_det);
  if (t <= delta_t) return false;
  hit.t = t;
  hit.b0 = e0 * inv_det;
  hit.b1 = e1 * inv_det;
  hit.b2 = e2 * inv_det;
  return true;
}

// Unit-diameter sphere at the origin. The discriminant is formed from the ray's closest approach to
// the centre (Haines et al., Ray Tracing Gems ch. 7), which stays accurate for far and small spheres.
CUDAPT_HD inline bool intersect_unit_sphere(vec3 o, vec3 d, float tmax, float& t_hit) {
  const float r2 = 0.25f;
  float a = glm::dot(d, d);
  float b = glm::dot(o, d);
  vec3 f = o - (b / a) * d;
  float disc = r2 - glm::dot(f, f);
  if (disc < 0.0f) return false;
  float c = glm::dot(o, o) - r2;
  float q = -(b + glm::sign(b) * glm::sqrt(a * disc));
  if (b == 0.0f) q = glm::sqrt(a * disc);
  float t0 = c / q, t1 = q / a;
  if (t0 > t1) {
    float s = t0;
    t0 = t1;
    t1 = s;
  }
  float t = t0 > 0.0f ? t0 : t1;
  if (t <= 0.0f || t >= tmax) return false;
  t_hit = t;
  return true;
}

// Slab test against an axis-aligned box; the far bound is widened by 2*gamma(3) so that rounding never
// culls a box the ray truly enters (pbrt-v4 Bounds3::IntersectP).
CUDAPT_HD inline bool intersect_aabb(vec3 bmin, vec3 bmax, vec3 o, vec3 inv_d, float tmax,
                                     float& t_enter) {
  vec3 t0 = (bmin - o) * inv_d;
  vec3 t1 = (bmax - o) * inv_d;
  vec3 tn = glm::min(t0, t1), tf = glm::max(t0, t1);
  float t_near = glm::max(glm::max(tn.x, tn.y), glm::max(tn.z, 0.0f));
  float t_far = glm::min(glm::min(tf.x, tf.y), glm::min(tf.z, tmax)) * (1.0f + 2.0f * gamma_bound(3));
  t_enter = t_near;
  return t_near <= t_far;
}

// Unit cube [-0.5, 0.5]^3: returns t and the axis (0..2) of the face hit.
CUDAPT_HD inline bool intersect_unit_box(vec3 o, vec3 d, float tmax, float& t_hit, int& axis) {
  vec3 inv_d = 1.0f / d;
  vec3 t0 = (vec3(-0.5f) - o) * inv_d;
  vec3 t1 = (vec3(0.5f) - o) * inv_d;
  vec3 tn = glm::min(t0, t1), tf = glm::max(t0, t1);
  int axis_near = tn.x > tn.y ? (tn.x > tn.z ? 0 : 2) : (tn.y > tn.z ? 1 : 2);
  int axis_far = tf.x < tf.y ? (tf.x < tf.z ? 0 : 2) : (tf.y < tf.z ? 1 : 2);
  float t_near = tn[axis_near], t_far = tf[axis_far];
  if (t_near > t_far) return false;
  if (t_near > 0.0f && t_near < tmax) {
    t_hit = t_near;
    axis = axis_near;
    return true;
  }
  if (t_far > 0.0f && t_far < tmax && t_near <= 0.0f) {
    t_hit = t_far;
    axis = axis_far;
    return true;
  }
  return false;
}

// Unit quad [-0.5, 0.5]^2 at z = 0 of the object space to_object maps the ray (origin, direction) into.
// The plane first: a ray meets most quads behind it or beyond its nearest hit, and those need no other
// coordinate of the ray in object space.
CUDAPT_HD inline bool intersect_unit_quad(const Affine3& to_object, vec3 origin, vec3 direction, float tmax,
                                          float& t_hit) {
  float dz = to_object.vector_row(2, direction);
  if (dz == 0.0f) return false;
  float t = -to_object.point_row(2, origin) / dz;
  if (!(t > 0.0f && t < tmax)) return false;
  float x = to_object.point_row(0, origin) + t * to_object.vector_row(0, direction);
  float y = to_object.point_row(1, origin) + t * to_object.vector_row(1, direction);
  if (glm::abs(x) > 0.5f || glm::abs(y) > 0.5f) return false;
  t_hit = t;
  return true;
}

}  // namespace cudapt
