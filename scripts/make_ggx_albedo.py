"""Writes core/include/cudapt/ggx_albedo.h: the directional albedos of cudapt's single-scattering GGX
lobes, measured with cudapt's own BSDF sampling (cudapt._core.probes, multiple scattering off):
- the conductor with F = 1, E(mu, roughness), and its hemispherical average E_avg(roughness) =
  2 int E mu dmu, for the reciprocal multiple-scattering lobe of metals (Kulla & Conty 2017);
- the white rough dielectric (reflection + transmission), E(mu, roughness, ior) from outside and from
  inside, which scales rough glass by 1 / E (Turquin 2019, the albedo scaling Cycles uses for its
  Multiscatter GGX glass).

  python3 scripts/make_ggx_albedo.py   (after building cudapt; rebuild afterwards)
"""
from multiprocessing import Pool

import numpy as np
from generated_header import float_rows, write_header

from cudapt._core import probes

SIZE = 16  # mu and roughness samples: mu = (i + 0.5) / SIZE, roughness = j / (SIZE - 1)
SAMPLES = 400_000
GLASS_SAMPLES = 60_000
# The glass table changes fastest near IOR 1 and at grazing angles: IOR samples are uniform in
# sqrt(z / GLASS_Z_MAX), z = (ior - 1) / (ior + 1) (up to ior 19), and mu samples uniform in sqrt(mu)
# from grazing to normal incidence.
GLASS_IOR_SIZE = 32
GLASS_Z_MAX = 0.9


def albedo(material, mu, rng, samples, front_face=True):
    if material["roughness"] == 0:
        return 1.0  # the delta lobes conserve energy exactly (only interpolation reads this row)
    wo = [float(np.sqrt(1 - mu * mu)), 0.0, float(mu)]
    _, weights, _, flags = probes.bsdf_sample(material, wo, rng.random((samples, 3), dtype=np.float32), front_face,
                                              "exact", False)
    e = float(np.where(flags > 0, weights[:, 0], 0.0).mean())
    assert np.isfinite(e) and e > 0, (material, mu, e)
    return min(e, 1.0)


def glass_ior(k):
    z = GLASS_Z_MAX * (k / (GLASS_IOR_SIZE - 1)) ** 2
    return (1 + z) / (1 - z)


def glass_row(key):
    """E over mu for one (side, ior index, roughness index), with its own random stream."""
    side, k, j = key
    rng = np.random.default_rng([2024, side, k, j])
    material = dict(kind="dielectric", specular_color=(1, 1, 1), base_color=(1, 1, 1), roughness=j / (SIZE - 1),
                    ior=glass_ior(k))
    return [albedo(material, max((i / (SIZE - 1)) ** 2, 1e-3), rng, GLASS_SAMPLES, front_face=side == 0)
            for i in range(SIZE)]


def main():
    rng = np.random.default_rng(2024)
    mus = [(i + 0.5) / SIZE for i in range(SIZE)]
    roughnesses = [j / (SIZE - 1) for j in range(SIZE)]
    metal = [[albedo(dict(kind="mirror", specular_color=(1, 1, 1), roughness=r), mu, rng, SAMPLES) for mu in mus]
             for r in roughnesses]
    averages = [2.0 * sum(e * mu for e, mu in zip(row, mus)) / SIZE for row in metal]
    with Pool() as pool:
        glass = pool.map(glass_row, [(side, k, j) for side in range(2) for k in range(GLASS_IOR_SIZE)
                                     for j in range(SIZE)])
    average_row = float_rows([averages], indent="")
    body = f"""constexpr int kGgxAlbedoSize = {SIZE};
constexpr int kGlassAlbedoIorSize = {GLASS_IOR_SIZE};
constexpr float kGlassAlbedoZMax = {GLASS_Z_MAX}f;

CUDAPT_HD inline float ggx_albedo_entry(int roughness_index, int mu_index) {{
  static const float table[kGgxAlbedoSize * kGgxAlbedoSize] = {{
{float_rows(metal)}}};
  return table[roughness_index * kGgxAlbedoSize + mu_index];
}}

// 2 int E(mu) mu dmu per roughness row.
CUDAPT_HD inline float ggx_average_albedo_entry(int roughness_index) {{
  static const float table[kGgxAlbedoSize] = {{{average_row}}};
  return table[roughness_index];
}}

// side 0: light arrives from outside (n_t / n_i = ior); side 1: from inside (1 / ior).
CUDAPT_HD inline float ggx_glass_albedo_entry(int side, int ior_index, int roughness_index, int mu_index) {{
  static const float table[2 * kGlassAlbedoIorSize * kGgxAlbedoSize * kGgxAlbedoSize] = {{
{float_rows(glass)}}};
  return table[((side * kGlassAlbedoIorSize + ior_index) * kGgxAlbedoSize + roughness_index) * kGgxAlbedoSize + mu_index];
}}
"""
    summary = (f"Directional albedos of the single-scattering\nGGX lobes: the conductor with F = 1, E(mu, "
               f"roughness), rows by roughness j / {SIZE - 1}, columns by mu = (i + 0.5) / {SIZE};\nthe white "
               f"dielectric by side, ior (z = (ior - 1) / (ior + 1) = {GLASS_Z_MAX} (k / {GLASS_IOR_SIZE - 1})^2), "
               f"roughness\nand mu = (i / {SIZE - 1})^2 (at least 1e-3).")
    path = write_header("ggx_albedo.h", "make_ggx_albedo.py", summary, body)
    print(f"wrote {path}; E(mu=0.53, roughness=1) = {metal[-1][SIZE // 2]:.4f}; glass ior "
          f"{glass_ior(15):.2f}, roughness 1, mu 0.28: {glass[15 * SIZE + SIZE - 1][SIZE // 2]:.4f}")


if __name__ == "__main__":
    main()
