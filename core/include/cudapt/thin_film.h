// Thin-film interference (Principled's Thin Film): a film of thickness d (nm) and index n_f on a surface
// reflects light that interferes with what the film's lower boundary reflects, so the Fresnel
// reflectance becomes a colour. The Airy sum of the film's multiple reflections is taken per
// polarisation, its phase terms integrated against each channel's spectral sensitivity in Fourier form
// (thin_film_table.h), after Belcour and Barla 2017 — the model Cycles uses, written here from the paper.
#pragma once
#include "material.h"
#include "microfacet.h"
#include "thin_film_table.h"

namespace cudapt {

// Thinner films are no film (Cycles' cutoff, in nm).
constexpr float kThinFilmCutoff = 0.1f;

CUDAPT_HD inline bool has_thin_film(const ThinFilm& film) { return film.thickness > kThinFilmCutoff; }

// The phases of a film-to-conductor boundary's reflection (n + ik relative to the film, Born and Wolf
// 14.4.1) as unit complex numbers (re, im) per polarisation.
struct ConductorPhases {
  vec2 phasor_s, phasor_p;
};
CUDAPT_HD inline ConductorPhases conductor_phases(float cos_i, float n, float k) {
  float sin2 = 1.0f - cos_i * cos_i;
  float a = n * n - k * k - sin2, b = 2.0f * n * k;
  float root = glm::sqrt(a * a + b * b);
  float u2 = glm::max(0.5f * (root + a), 0.0f), v2 = glm::max(0.5f * (root - a), 0.0f);
  float u = glm::sqrt(u2), v = glm::sqrt(v2);
  ConductorPhases r;
  auto unit_phasor = [](float re, float im) {
    float length = glm::sqrt(re * re + im * im);
    return length > 0.0f ? vec2(re, im) / length : vec2(1.0f, 0.0f);
  };
  r.phasor_s = unit_phasor(cos_i * cos_i - u2 - v2, -2.0f * cos_i * v);
  float m2 = n * n + k * k;
  r.phasor_p = unit_phasor(m2 * m2 * cos_i * cos_i - (u2 + v2), 2.0f * cos_i * (b * u - (n * n - k * k) * v));
  return r;
}

// Channel c's sensitivity integrals at optical path difference opd (nm): (cosine, sine) parts, zero past
// the table (incoherent).
CUDAPT_HD inline vec2 thin_film_sensitivity(int c, float opd) {
  float x = opd * float(kThinFilmTableSize - 1) / kThinFilmMaxOpd;
  if (!(x < float(kThinFilmTableSize - 1))) return vec2(0.0f);
  TableCell cell = table_cell(x, kThinFilmTableSize);
  return vec2(linear(cell, [c](int i) { return thin_film_entry(i, c); }),
              linear(cell, [c](int i) { return thin_film_entry(i, c + 3); }));
}

// One polarisation's Airy sum, integrated over channel c: r12 the film's top reflectance, r23 its
// bottom's, phasor the phase both reflections add on a round trip (unit complex).
CUDAPT_HD inline float airy_channel(int c, float r12, float r23, float opd, vec2 phasor) {
  float t121 = 1.0f - r12, r123 = r12 * r23;
  if (!(r123 < 1.0f)) return 1.0f;
  float through = t121 * t121 * r23 / (1.0f - r123);  // what the film's inside sends back, summed
  float reflectance = r12 + through;
  float amplitude = through - t121, step = glm::sqrt(r123);
  vec2 turn = phasor;  // phasor^m
  for (int m = 1; m <= 3; ++m) {  // the terms past the third change nothing visible (Belcour and Barla)
    amplitude *= step;
    vec2 s = thin_film_sensitivity(c, float(m) * opd);
    reflectance += 2.0f * amplitude * (turn.x * s.x - turn.y * s.y);  // Re(phasor^m (C + iS))
    turn = vec2(turn.x * phasor.x - turn.y * phasor.y, turn.x * phasor.y + turn.y * phasor.x);
  }
  return reflectance;
}

// The top boundary and the path difference shared by the dielectric and conductor cases: the film's
// index blends from the outside's below 1 nm, where the wave optics no longer holds (as Cycles).
struct FilmTop {
  PolarizedReflection top;
  float film_ior, cos_film, opd;
};
CUDAPT_HD inline FilmTop film_top(float cos_i, const ThinFilm& film) {
  FilmTop f;
  float t = glm::clamp(film.thickness, 0.0f, 1.0f);
  f.film_ior = film.thickness < 1.0f ? 1.0f + (film.ior - 1.0f) * t * t * (3.0f - 2.0f * t) : film.ior;
  f.top = polarized_dielectric(cos_i, f.film_ior);
  f.cos_film = f.top.cos_t;
  f.opd = 2.0f * f.film_ior * film.thickness * f.cos_film;
  return f;
}

// The reflectance per channel of a dielectric of relative index eta under the film, from cos_i > 0.
CUDAPT_HD inline vec3 thin_film_dielectric(float cos_i, float eta, const ThinFilm& film) {
  FilmTop f = film_top(cos_i, film);
  if (f.top.total) return vec3(1.0f);
  PolarizedReflection bottom = polarized_dielectric(f.cos_film, eta / f.film_ior);
  if (bottom.total) return vec3(1.0f);
  // The round trip's phase: the bottom reflection's sign and the top's seen from inside (its negative).
  vec2 phase = bottom.phase_sign * -f.top.phase_sign;
  vec3 r;
  for (int c = 0; c < 3; ++c)
    r[c] = 0.5f * (airy_channel(c, f.top.reflectance.x, bottom.reflectance.x, f.opd, vec2(phase.x, 0.0f)) +
                   airy_channel(c, f.top.reflectance.y, bottom.reflectance.y, f.opd, vec2(phase.y, 0.0f)));
  return glm::clamp(r, vec3(0.0f), vec3(1.0f));
}

// The same over a metal given per channel by its reflectance at normal incidence f0 and at 82 degrees
// f82 (Principled's F82 Tint): its complex index n + ik estimated from them (Gulbrandsen's artist-friendly
// mapping, as Cycles), which gives the bottom boundary's phases; its reflectances come from the F82 model
// at the film's relative index.
CUDAPT_HD inline vec3 thin_film_metal(float cos_i, vec3 f0, vec3 f82, const ThinFilm& film) {
  FilmTop f = film_top(cos_i, film);
  if (f.top.total) return vec3(1.0f);
  vec3 r;
  for (int c = 0; c < 3; ++c) {
    float r0 = glm::clamp(f0[c], 0.0f, 0.999f), g = glm::clamp(f82[c], 0.0f, 1.0f), root = glm::sqrt(r0);
    float n = glm::mix((1.0f + root) / (1.0f - root), (1.0f - r0) / (1.0f + r0), g);
    float k = glm::sqrt(glm::max((r0 * (n + 1.0f) * (n + 1.0f) - (n - 1.0f) * (n - 1.0f)) / (1.0f - r0), 0.0f));
    float nf = n / f.film_ior, kf = k / f.film_ior;
    ConductorPhases bottom = conductor_phases(f.cos_film, nf, kf);
    float f0_film = ((nf - 1.0f) * (nf - 1.0f) + kf * kf) / ((nf + 1.0f) * (nf + 1.0f) + kf * kf);
    float r23 = f82_fresnel(f0_film, f82_b(f0_film, g), f.cos_film);
    vec2 ps = bottom.phasor_s * -f.top.phase_sign.x, pp = bottom.phasor_p * -f.top.phase_sign.y;
    r[c] = 0.5f * (airy_channel(c, f.top.reflectance.x, r23, f.opd, ps) +
                   airy_channel(c, f.top.reflectance.y, r23, f.opd, pp));
  }
  return glm::clamp(r, vec3(0.0f), vec3(1.0f));
}

}  // namespace cudapt
