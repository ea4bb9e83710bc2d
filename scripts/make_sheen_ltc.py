"""Writes core/include/cudapt/sheen_ltc.h: the shape of Cycles' Sheen BSDF (Microfiber), measured from
Cycles' own renders. Cycles' lobe is a linearly transformed cosine (Zeltner et al. 2022) whose inverse
transform is [[a, 0, b], [0, a, 0], [0, 0, 1]] in the frame of the normal and the view's tangential
direction, a and b from a fitted table per (mu_o, roughness), with its albedo (sheen_albedo.h) as weight:
f cos = E(mu_o) z a^2 / (pi ((a x + b z)^2 + a^2 y^2 + z^2)^2). Here, per roughness j / 15, a sheen sphere
(white, black world) lit by a sun from three directions is seen by an orthographic camera: every pixel is
one (wo, wi) pair, its value E(mu_o) times that expression (the sun's strength 1); a and b are fitted per
mu_o bin ((i + 0.5) / 16) by least squares over the pixels of the three renders (a cell without enough
light takes its row's nearest fitted one).

  python3 scripts/make_sheen_ltc.py   (needs bpy and cudapt, after make_sheen_albedo.py; rebuild afterwards)
"""
import math
import os
import re
import tempfile

import bpy
import mathutils
import numpy as np
from cycles_render import cycles_scene, ortho_camera, render, sheen_sphere, world
from generated_header import INCLUDE, float_rows, write_header

SIZE = 16
RES = 160
SAMPLES = 256
SUNS = ((0.0, 0.0), (50.0, 0.0), (50.0, 90.0))  # (angle from the camera axis, azimuth) in degrees


def albedo_table() -> np.ndarray:
    text = open(os.path.join(INCLUDE, "sheen_albedo.h")).read()
    body = text[text.index("table[kSheenAlbedoSize * kSheenAlbedoSize] = {"):]
    body = body[:body.index("};")]
    return np.array([float(v) for v in re.findall(r"([0-9.]+)f", body)]).reshape(SIZE, SIZE)


def sun_lit(roughness: float, sun: tuple, path: str):
    """The sheen sphere under a sun of strength 1 (no other light), and the direction towards the sun."""
    scene = cycles_scene(RES, RES, SAMPLES)
    scene.cycles.max_bounces = 1
    world(scene, 0.0)
    sheen_sphere(roughness)
    lamp = bpy.data.objects.new("sun", bpy.data.lights.new("sun", "SUN"))
    lamp.data.energy, lamp.data.angle = 1.0, 0.0
    lamp.rotation_euler = tuple(math.radians(v) for v in (sun[0], 0.0, sun[1]))  # +z turned towards the sun
    scene.collection.objects.link(lamp)
    ortho_camera(scene, 2.0, 5.0)
    bpy.context.view_layer.update()
    light = np.array(lamp.matrix_world.to_3x3() @ mathutils.Vector((0, 0, 1)))
    return render(scene, path).mean(axis=-1), light / np.linalg.norm(light)


def samples(image: np.ndarray, light: np.ndarray):
    """Per pixel on the sphere: mu_o, the light's local (x, y, z) and the value."""
    centres = (np.arange(RES) + 0.5) / RES * 2.0 - 1.0
    px, py = np.meshgrid(centres, -centres)  # image row 0 at the top: +y up
    rho2 = px * px + py * py
    inside = rho2 < 0.995  # off the silhouette's last pixels
    n = np.stack([px, py, np.sqrt(np.clip(1 - rho2, 0, 1))], axis=-1)[inside]
    view = np.array([0.0, 0.0, 1.0])
    mu_o = n @ view
    t = view - n * mu_o[:, None]
    t /= np.maximum(np.linalg.norm(t, axis=-1, keepdims=True), 1e-9)
    b = np.cross(n, t)
    local = np.stack([t @ light, b @ light, n @ light], axis=-1)
    return mu_o, local, image[inside]


def model(a, b, local):
    x, y, z = local[..., 0], local[..., 1], local[..., 2]
    length2 = (a * x + b * z) ** 2 + (a * y) ** 2 + z * z
    return np.maximum(z, 0.0) * (a / length2) ** 2 / math.pi


def fit(local, values):
    """(a, b) minimising the squared error of model(a, b) against values: a grid, then a finer one."""
    best = (1.0, 0.0, np.inf)
    for lo_a, hi_a, lo_b, hi_b, steps in ((0.02, 2.0, -2.0, 2.0, 100), (None, None, None, None, 60)):
        if lo_a is None:
            a0, b0 = best[0], best[1]
            lo_a, hi_a, lo_b, hi_b = a0 * 0.9, a0 * 1.1, b0 - 0.05, b0 + 0.05
        for a in np.linspace(lo_a, hi_a, steps):
            err = ((model(a, np.linspace(lo_b, hi_b, steps)[:, None], local[None]) - values[None]) ** 2).sum(axis=1)
            k = int(np.argmin(err))
            if err[k] < best[2]:
                best = (float(a), float(np.linspace(lo_b, hi_b, steps)[k]), float(err[k]))
    return best[0], best[1]


def main():
    albedo = albedo_table()
    a_table, b_table = np.ones((SIZE, SIZE)), np.zeros((SIZE, SIZE))
    fitted = np.zeros((SIZE, SIZE), bool)
    with tempfile.TemporaryDirectory() as tmp:
        for j in range(1, SIZE):  # roughness 0 reflects nothing (Cycles clamps it to 1e-3)
            roughness = j / (SIZE - 1)
            mus, locals_, values = [], [], []
            for k, sun in enumerate(SUNS):
                image, light = sun_lit(roughness, sun, os.path.join(tmp, f"r{j}s{k}.exr"))
                mu, local, v = samples(image, light)
                mus.append(mu), locals_.append(local), values.append(v)
            mu, local, v = np.concatenate(mus), np.concatenate(locals_), np.concatenate(values)
            for i in range(SIZE):
                pick = (mu >= i / SIZE) & (mu < (i + 1) / SIZE) & (local[:, 2] > 0.02)
                e = np.interp(mu[pick], (np.arange(SIZE) + 0.5) / SIZE, albedo[j])
                ok = e > 1e-4
                if ok.sum() < 20:
                    continue
                a_table[j, i], b_table[j, i] = fit(local[pick][ok], v[pick][ok] / e[ok])
                fitted[j, i] = True
            # cells without enough light (the grazing bin past the silhouette; an albedo of about 0) take
            # their row's nearest fitted cell
            done = np.flatnonzero(fitted[j])
            for i in range(SIZE):
                if not fitted[j, i] and done.size:
                    k = done[np.argmin(np.abs(done - i))]
                    a_table[j, i], b_table[j, i] = a_table[j, k], b_table[j, k]
            print(f"roughness {roughness:.3f}: a {np.round(a_table[j], 3)}\n  b {np.round(b_table[j], 3)}", flush=True)
    a_table[0], b_table[0] = a_table[1], b_table[1]
    body = f"constexpr int kSheenLtcSize = {SIZE};\n\n"
    body += "// Rows by roughness j / 15, columns by mu_o = (i + 0.5) / 16: the transform's a, then its b.\n"
    body += "CUDAPT_HD inline float sheen_ltc_entry(int which, int roughness_index, int mu_index) {\n"
    body += "  static const float table[2 * kSheenLtcSize * kSheenLtcSize] = {\n"
    body += float_rows(a_table) + ",\n" + float_rows(b_table) + "\n"
    body += "  };\n  return table[(which * kSheenLtcSize + roughness_index) * kSheenLtcSize + mu_index];\n}\n"
    print(write_header("sheen_ltc.h", "make_sheen_ltc.py",
                       "The shape of Cycles' Microfiber Sheen BSDF, fitted to Cycles' own renders of a sheen\n"
                       "sphere under a sun: the inverse LTC transform [[a, 0, b], [0, a, 0], [0, 0, 1]] per\n"
                       "(mu_o, roughness).", body))


if __name__ == "__main__":
    main()
