"""Writes core/include/cudapt/ggx_albedo.h: the directional albedo E(mu, roughness) of the single-
scattering GGX conductor with F = 1, measured with cudapt's own BSDF sampling (cudapt._core.probes,
multiple scattering off), and its hemispherical average E_avg(roughness) = 2 int E mu dmu. The BSDFs
use them to add back the energy single scattering loses (Kulla & Conty 2017).

  python3 scripts/make_ggx_albedo.py   (after building cudapt; rebuild afterwards)
"""
import numpy as np
from generated_header import write_header

from cudapt._core import probes

SIZE = 16  # mu and roughness samples: mu = (i + 0.5) / SIZE, roughness = j / (SIZE - 1)
SAMPLES = 400_000


def albedo(mu, roughness, rng):
    wo = [float(np.sqrt(1 - mu * mu)), 0.0, float(mu)]
    material = dict(kind="mirror", specular_color=(1, 1, 1), roughness=float(roughness))
    _, weights, _, flags = probes.bsdf_sample(material, wo, rng.random((SAMPLES, 3), dtype=np.float32), True,
                                              "exact", False)
    return float(np.where(flags > 0, weights[:, 0], 0.0).mean())


def main():
    rng = np.random.default_rng(2024)
    table = [[albedo((i + 0.5) / SIZE, j / (SIZE - 1), rng) for i in range(SIZE)] for j in range(SIZE)]
    table = [[min(e, 1.0) for e in row] for row in table]
    averages = [2.0 * sum(e * (i + 0.5) / SIZE for i, e in enumerate(row)) / SIZE for row in table]
    rows = ",\n".join("      " + ", ".join(f"{e:.6f}f" for e in row) for row in table)
    average_row = ", ".join(f"{e:.6f}f" for e in averages)
    body = f"""constexpr int kGgxAlbedoSize = {SIZE};

CUDAPT_HD inline float ggx_albedo_entry(int roughness_index, int mu_index) {{
  static const float table[kGgxAlbedoSize * kGgxAlbedoSize] = {{
{rows}}};
  return table[roughness_index * kGgxAlbedoSize + mu_index];
}}

// 2 int E(mu) mu dmu per roughness row.
CUDAPT_HD inline float ggx_average_albedo_entry(int roughness_index) {{
  static const float table[kGgxAlbedoSize] = {{{average_row}}};
  return table[roughness_index];
}}
"""
    summary = (f"Directional albedo of the single-scattering\nGGX conductor with F = 1, E(mu, roughness), rows "
               f"by roughness j / {SIZE - 1}, columns by mu = (i + 0.5) / {SIZE}.")
    path = write_header("ggx_albedo.h", "make_ggx_albedo.py", summary, body)
    print(f"wrote {path}; E(mu=0.53, roughness=1) = {table[-1][SIZE // 2]:.4f}")


if __name__ == "__main__":
    main()
