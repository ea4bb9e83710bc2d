"""Writes core/include/cudapt/sheen_albedo.h: the directional albedo E(mu, roughness) of Cycles' Sheen BSDF
(Microfiber: Zeltner et al.'s LTC sheen, the Principled BSDF's sheen layer), measured from Cycles itself:
for each roughness j / 15 a white sheen sphere in a white furnace (a uniform world of radiance 1, an
orthographic camera, each pixel sampled at its centre) shows E(mu) at every pixel, mu = cos(view, normal)
= sqrt(1 - rho^2) at the normalised distance rho from the sphere's centre; pixels are averaged in 16 bins of
mu, centred on (i + 0.5) / 16. Cycles' own table is not copied: this is what it renders.

  python3 scripts/make_sheen_albedo.py   (needs bpy and cudapt; rebuild afterwards)
"""
import os
import tempfile

import numpy as np
from cycles_render import cycles_scene, ortho_camera, render, sheen_sphere, world
from generated_header import float_rows, write_header

SIZE = 16
RES = 192
SAMPLES = 512


def furnace(roughness: float, path: str) -> np.ndarray:
    scene = cycles_scene(RES, RES, SAMPLES)
    world(scene, 1.0)
    sheen_sphere(roughness)
    ortho_camera(scene, 2.0, 5.0)
    return render(scene, path).mean(axis=-1)


def albedo_row(image: np.ndarray) -> list:
    centres = (np.arange(RES) + 0.5) / RES * 2.0 - 1.0
    x, y = np.meshgrid(centres, centres)
    rho2 = x * x + y * y
    inside = rho2 < 0.995  # off the silhouette's last pixels
    mu = np.sqrt(np.clip(1.0 - rho2, 0.0, 1.0))
    row = []
    for i in range(SIZE):
        lo, hi = i / SIZE, (i + 1) / SIZE
        ring = inside & (mu >= lo) & (mu < hi)
        row.append(float(image[ring].mean()) if ring.any() else float("nan"))
    # the grazing bin has no pixel inside the silhouette: continued from its two neighbours
    if np.isnan(row[0]):
        row[0] = 2.0 * row[1] - row[2]
    return row


def main():
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for j in range(SIZE):
            rows.append(albedo_row(furnace(max(j / (SIZE - 1), 1e-3), os.path.join(tmp, f"r{j}.exr"))))
            print(f"roughness {j / (SIZE - 1):.3f}: E = {np.round(rows[-1], 3)}", flush=True)
    table = np.clip(np.array(rows), 0.0, 1.0)
    mu = (np.arange(SIZE) + 0.5) / SIZE
    average = [float(2.0 * np.sum(r * mu) / SIZE) for r in table]  # 2 int E(mu) mu dmu, midpoint rule
    body = f"constexpr int kSheenAlbedoSize = {SIZE};\n\n"
    body += "CUDAPT_HD inline float sheen_albedo_entry(int roughness_index, int mu_index) {\n"
    body += "  static const float table[kSheenAlbedoSize * kSheenAlbedoSize] = {\n"
    body += float_rows(table) + "\n"
    body += "  };\n  return table[roughness_index * kSheenAlbedoSize + mu_index];\n}\n\n"
    body += "// 2 int E(mu) mu dmu per roughness row.\n"
    body += "CUDAPT_HD inline float sheen_average_albedo_entry(int roughness_index) {\n"
    body += "  static const float table[kSheenAlbedoSize] = {" + float_rows([average], indent="") + "};\n"
    body += "  return table[roughness_index];\n}\n"
    print(write_header("sheen_albedo.h", "make_sheen_albedo.py",
                       "Directional albedo of Cycles' Microfiber Sheen BSDF, measured from Cycles' own\n"
                       "renders of a white sheen sphere in a white furnace: rows by roughness j / 15, columns by\n"
                       "mu = (i + 0.5) / 16.", body))


if __name__ == "__main__":
    main()
