"""Writes core/include/cudapt/specular_albedo.h: how much of the light a Principled BSDF's dielectric
specular layer reflects, as Cycles weighs the diffuse base under it (1 - this albedo, at the outgoing
direction). Per roughness, mu = cos(theta_o) and IOR: the mean over cudapt's own GGX visible-normal
samples (cudapt._core.probes) of the exact Fresnel factor at each sampled facet, normalised as
s = (F - F0) / (1 - F0) (a sample sent below the horizon counts 0), so the layer's albedo is
F0 + (1 - F0) s. Axes as Cycles' table of the same quantity: roughness i / 15, mu j / 15 (at least
1e-4), z = k / 15 with F0 = z^4.

  python3 scripts/make_specular_albedo.py   (after building cudapt; rebuild afterwards)
"""
from multiprocessing import Pool

import numpy as np
from generated_header import float_rows, write_header

from cudapt._core import probes

SIZE = 16
SAMPLES = 1 << 16


def fresnel(cos_i: np.ndarray, eta: float) -> np.ndarray:
    """The exact dielectric Fresnel reflectance over an array (checked against the core's in main)."""
    sin2_t = (1.0 - cos_i * cos_i) / (eta * eta)
    cos_t = np.sqrt(np.maximum(1.0 - sin2_t, 0.0))
    parallel = (eta * cos_i - cos_t) / (eta * cos_i + cos_t)
    perpendicular = (cos_i - eta * cos_t) / (cos_i + eta * cos_t)
    return np.where(sin2_t >= 1.0, 1.0, 0.5 * (parallel ** 2 + perpendicular ** 2))


def ior_of(k: int) -> float:
    z = min(max(k / (SIZE - 1), 1e-4), 0.99)
    r = z * z  # sqrt(F0)
    return (1 + r) / (1 - r)


def row(key):
    """s over mu for one (ior index, roughness index), with its own random stream."""
    k, i = key
    eta, roughness = ior_of(k), i / (SIZE - 1)
    f0 = ((eta - 1) / (eta + 1)) ** 2
    rng = np.random.default_rng([2026, k, i])
    values = []
    for j in range(SIZE):
        mu = max(j / (SIZE - 1), 1e-4)
        wo = np.array([np.sqrt(1 - mu * mu), 0.0, mu])
        if roughness == 0:  # the smooth layer: Fresnel at the normal itself
            values.append(float((probes.fresnel(mu, eta, "exact") - f0) / (1 - f0)))
            continue
        material = dict(kind="mirror", specular_color=(1, 1, 1), roughness=roughness)
        directions, _, _, flags = probes.bsdf_sample(material, list(map(float, wo)),
                                                     rng.random((SAMPLES, 3), dtype=np.float32), True, "exact", False)
        h = directions + wo
        h /= np.linalg.norm(h, axis=1, keepdims=True)
        cos_h = np.clip(h @ wo, 0.0, 1.0)
        s = np.where(flags > 0, (fresnel(cos_h, eta) - f0) / (1 - f0), 0.0)
        values.append(float(np.clip(s.mean(), 0.0, 1.0)))
    return values


def main():
    for c, eta in ((0.1, 1.5), (0.7, 1.33), (0.99, 2.4)):
        assert abs(fresnel(np.array([c]), eta)[0] - probes.fresnel(c, eta, "exact")) < 1e-6
    with Pool() as pool:
        table = pool.map(row, [(k, i) for k in range(SIZE) for i in range(SIZE)])
    rows = float_rows(table)
    body = f"""constexpr int kSpecularAlbedoSize = {SIZE};

// s of (ior index k, roughness index i, mu index j).
CUDAPT_HD inline float specular_albedo_entry(int ior_index, int roughness_index, int mu_index) {{
  static const float table[kSpecularAlbedoSize * kSpecularAlbedoSize * kSpecularAlbedoSize] = {{
{rows}}};
  return table[(ior_index * kSpecularAlbedoSize + roughness_index) * kSpecularAlbedoSize + mu_index];
}}
"""
    summary = ("The Fresnel share s of a dielectric GGX specular layer, F = F0 + (1 - F0) s,\naveraged over "
               f"its visible facets: rows by z = k / {SIZE - 1} (F0 = z^4) and roughness i / {SIZE - 1}, "
               f"columns by mu = j / {SIZE - 1}.")
    path = write_header("specular_albedo.h", "make_specular_albedo.py", summary, body)
    print(f"wrote {path}; IOR {ior_of(6):.3f}, roughness 0.53, mu 0.67: s = {table[6 * SIZE + 8][10]:.4f}")


if __name__ == "__main__":
    main()
