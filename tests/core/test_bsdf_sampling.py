"""The BSDFs as Mitsuba 3 tests its own: a chi-square test of each lobe mix's sampling against its pdf,
reciprocity, white furnaces, and the exact delta lobes of roughness 0."""
import math

import numpy as np
import pytest

from cudapt._core import probes

THETA_BINS, PHI_BINS = 20, 40
SAMPLES = 200_000


def direction(theta_o):
    return [math.sin(theta_o), 0.0, math.cos(theta_o)]


def to_dirs(cos_t, phi):
    s = np.sqrt(np.clip(1 - cos_t * cos_t, 0, 1))
    return np.stack([s * np.cos(phi), s * np.sin(phi), cos_t], axis=-1).astype(np.float32)


def integrate_pdf(material, wo, front_face, samples):
    """Each (cos theta, phi) bin's probability by the midpoint rule on 4x4 points per cell. A cell is
    split in four (up to 8 times) while its estimate disagrees with its centre's, while it holds
    samples (to level 5), or while it holds far more samples than it integrates to: narrow lobes
    (roughness 0.05 refracted) and grazing spikes fall between the points of any fixed grid."""
    cos_s, phi_s = samples[:, 2], np.mod(np.arctan2(samples[:, 1], samples[:, 0]), 2 * np.pi)
    # Cells are (level, i, j) on a grid of (THETA_BINS x PHI_BINS) * 2^level.
    i, j = np.meshgrid(np.arange(THETA_BINS), np.arange(PHI_BINS), indexing="ij")
    i, j = i.ravel(), j.ravel()
    result = np.zeros(THETA_BINS * PHI_BINS)
    k = (np.arange(4) + 0.5) / 4
    for level in range(9):
        nt, np_ = THETA_BINS << level, PHI_BINS << level
        c0, c1 = -1 + 2 * i / nt, -1 + 2 * (i + 1) / nt
        p0, p1 = 2 * np.pi * j / np_, 2 * np.pi * (j + 1) / np_
        cc = np.broadcast_to(c0[:, None, None] + (c1 - c0)[:, None, None] * k[None, :, None], (len(i), 4, 4))
        pp = np.broadcast_to(p0[:, None, None] + (p1 - p0)[:, None, None] * k[None, None, :], (len(i), 4, 4))
        _, pdf = probes.bsdf_eval(material, wo, to_dirs(cc, pp).reshape(-1, 3), front_face)
        area = (c1 - c0) * (p1 - p0)
        fine = pdf.reshape(len(i), 16).astype(np.float64).mean(axis=1) * area
        _, centre = probes.bsdf_eval(material, wo, to_dirs((c0 + c1) / 2, (p0 + p1) / 2), front_face)
        centre = centre.astype(np.float64) * area
        keys, counts = np.unique(np.minimum(((cos_s + 1) / 2 * nt).astype(np.int64), nt - 1) * np_ +
                                 np.minimum((phi_s / (2 * np.pi) * np_).astype(np.int64), np_ - 1), return_counts=True)
        at = np.minimum(np.searchsorted(keys, i * np_ + j), len(keys) - 1)
        seen = np.where(keys[at] == i * np_ + j, counts[at], 0) / len(samples)
        # Unresolved: the centre disagrees, or samples fell in it (to level 5), or far more than it holds.
        split = (np.abs(fine - centre) > 1e-4 * fine + 1e-10) | ((seen > 0) & (level < 5)) | \
                (seen > 2 * fine + 20 / len(samples))
        split &= level < 8
        owner = (i >> level) * PHI_BINS + (j >> level)
        np.add.at(result, owner[~split], fine[~split])
        i, j = i[split], j[split]
        if not len(i):
            break
        i = np.concatenate([2 * i, 2 * i, 2 * i + 1, 2 * i + 1])
        j = np.concatenate([2 * j, 2 * j + 1, 2 * j, 2 * j + 1])
    return result


def chi_square_p_value(observed, expected):
    """Pearson's test with bins of expected count < 5 pooled; the p-value from the Wilson-Hilferty
    approximation of the chi-square distribution (no scipy here)."""
    order = np.argsort(expected)
    obs, exp = observed[order], expected[order]
    pooled_o, pooled_e, acc_o, acc_e = [], [], 0.0, 0.0
    for o, e in zip(obs, exp):
        acc_o += o
        acc_e += e
        if acc_e >= 5:
            pooled_o.append(acc_o)
            pooled_e.append(acc_e)
            acc_o = acc_e = 0.0
    if acc_e > 0 and pooled_e:
        pooled_o[-1] += acc_o
        pooled_e[-1] += acc_e
    o, e = np.array(pooled_o), np.array(pooled_e)
    chi2 = float(((o - e) ** 2 / e).sum())
    dof = len(o) - 1
    z = ((chi2 / dof) ** (1 / 3) - (1 - 2 / (9 * dof))) / math.sqrt(2 / (9 * dof))
    return 0.5 * math.erfc(z / math.sqrt(2)), chi2, dof


MATERIALS = {
    "rough mirror": dict(kind="mirror", specular_color=(0.9, 0.8, 0.7)),
    "rough glass": dict(kind="dielectric", ior=1.5),
    "rough glass from inside": dict(kind="dielectric", ior=1.5),
    "principled plastic": dict(kind="principled", base_color=(0.6, 0.3, 0.2), ior=1.45),
    "principled metal": dict(kind="principled", base_color=(0.9, 0.6, 0.3), metallic=1.0),
    "principled mix": dict(kind="principled", base_color=(0.5, 0.5, 0.8), metallic=0.3, transmission=0.4, ior=1.33),
    # Anisotropic along the probes' tangent +x (wo lies in the x-z plane, along it).
    "anisotropic mirror": dict(kind="mirror", specular_color=(0.9, 0.8, 0.7), anisotropy=0.8),
    "anisotropic principled mix": dict(kind="principled", base_color=(0.5, 0.5, 0.8), metallic=0.5,
                                       transmission=0.3, ior=1.45, anisotropy=0.6),
}


@pytest.mark.parametrize("roughness", [0.05, 0.3, 1.0])
@pytest.mark.parametrize("theta_o", [0.3, 1.3])
@pytest.mark.parametrize("name", list(MATERIALS))
def test_sampling_matches_pdf_chi_square(name, theta_o, roughness):
    material = dict(MATERIALS[name], roughness=roughness)
    front = "inside" not in name
    wo = direction(theta_o)
    rng = np.random.default_rng(7)
    dirs, weights, pdfs, flags = probes.bsdf_sample(material, wo, rng.random((SAMPLES, 3), dtype=np.float32), front)
    sampled = flags == 1
    assert np.all(np.isfinite(weights[sampled])) and np.all(pdfs[sampled] > 0)
    d = dirs[sampled]
    ci = np.clip(((d[:, 2] + 1) / 2 * THETA_BINS).astype(int), 0, THETA_BINS - 1)
    pi = np.clip((np.mod(np.arctan2(d[:, 1], d[:, 0]), 2 * np.pi) / (2 * np.pi) * PHI_BINS).astype(int), 0, PHI_BINS - 1)
    observed = np.bincount(ci * PHI_BINS + pi, minlength=THETA_BINS * PHI_BINS).astype(np.float64)
    expected = integrate_pdf(material, wo, front, d) * SAMPLES
    # The pdf integrates to the share of non-delta, valid samples (lost ones fall below the surface).
    assert expected.sum() == pytest.approx(observed.sum(), rel=0.02)
    p, chi2, dof = chi_square_p_value(observed, expected)
    assert p > 1e-3, f"{name}: chi2 {chi2:.1f} with {dof} dof, p = {p:.2e}"
    # The sampled weight is f |cos| / pdf of the same direction, as eval_bsdf gives it.
    f, pdf = probes.bsdf_eval(material, wo, d[:2000], front)
    np.testing.assert_allclose(weights[sampled][:2000] * pdf[:, None], f, rtol=2e-3, atol=1e-6)


def albedo(material, theta_o, front=True, n=100_000, multiscatter=True):
    """Directional albedo: the mean sample weight (lost samples count 0), per channel."""
    rng = np.random.default_rng(3)
    _, weights, _, flags = probes.bsdf_sample(material, direction(theta_o), rng.random((n, 3), dtype=np.float32), front,
                                              "exact", multiscatter)
    return np.where((flags > 0)[:, None], weights, 0.0).mean(axis=0)


@pytest.mark.parametrize("roughness", [0.1, 0.5, 1.0])
def test_multiscatter_ggx_metal_conserves_energy(roughness):
    # Single scattering loses up to ~40% at roughness 1 (the table it is compensated with comes from
    # this very sampling: scripts/make_ggx_albedo.py); with the compensation a white metal is 1.
    metal = dict(kind="principled", base_color=(1, 1, 1), metallic=1.0, roughness=roughness)
    for theta_o in (0.2, 0.8, 1.3):
        single = albedo(metal, theta_o, multiscatter=False).max()
        multi = albedo(metal, theta_o).max()
        assert multi == pytest.approx(1.0, abs=0.025), (theta_o, single, multi)
        assert single <= multi
    # A coloured metal gains less than its colour's share: the added energy is weighted by F0.
    gold = albedo(dict(metal, base_color=(1.0, 0.5, 0.1)), 0.8)
    assert gold[0] > gold[1] > gold[2]


@pytest.mark.parametrize("ior", [1.0001, 1.5, 4.0, 10.0])
def test_multiscatter_ggx_glass_conserves_energy(ior):
    # White rough glass loses nothing in reality; single scattering loses up to ~70% from inside at
    # roughness 1. Scaled by 1 / E(mu_o) (the table from this very sampling) it is 1 at every angle,
    # from outside and from inside, except within a few degrees of grazing.
    for roughness in (0.1, 0.5, 1.0):
        glass = dict(kind="dielectric", ior=ior, base_color=(1, 1, 1), roughness=roughness)
        for front in (True, False):
            for theta_o in (0.2, 1.0, 1.45):
                single = albedo(glass, theta_o, front, multiscatter=False).max()
                multi = albedo(glass, theta_o, front).max()
                assert multi == pytest.approx(1.0, abs=0.025), (roughness, front, theta_o, single, multi)
                assert single <= multi + 0.005
    # Blender's "GGX" distribution: the material asks for single scattering whatever the switch says.
    glass = dict(kind="dielectric", ior=ior, base_color=(1, 1, 1), roughness=1.0)
    assert albedo(dict(glass, multiscatter=False), 0.2).max() == pytest.approx(
        albedo(glass, 0.2, multiscatter=False).max(), abs=1e-6)


@pytest.mark.parametrize("ior", [1.0001, 1.5, 4.0])
@pytest.mark.parametrize("roughness", [0.0, 0.3, 1.0])
def test_white_furnace(ior, roughness):
    white = (1.0, 1.0, 1.0)
    for theta_o in (0.2, 1.0, 1.5):
        # Energy that single-scattering GGX loses between facets is never more than it should have.
        for m in (dict(kind="mirror", specular_color=white), dict(kind="dielectric", ior=ior, base_color=white),
                  dict(kind="principled", base_color=white, metallic=1.0),
                  dict(kind="principled", base_color=white, ior=ior, transmission=1.0)):
            a = albedo(dict(m, roughness=roughness), theta_o).max()
            assert a <= 1.0 + 0.01, (m, theta_o, a)
            if roughness == 0.0:
                assert a == pytest.approx(1.0, abs=1e-4), (m, theta_o, a)  # delta lobes: exactly 1
        # The diffuse base under the specular layer: reflection F plus the diffuse (1 - F) add up to 1.
        plastic = albedo(dict(kind="principled", base_color=white, ior=ior, roughness=roughness), theta_o).max()
        assert plastic <= 1.0 + 0.025, (ior, roughness, theta_o, plastic)
        if roughness <= 0.3 and theta_o < 1.2:
            assert plastic == pytest.approx(1.0, abs=0.025), (ior, roughness, theta_o, plastic)


def test_anisotropy_stretches_the_lobe_along_the_tangent():
    """Cycles' alphas: alpha / aspect along the tangent (+x here), alpha * aspect across it, aspect =
    sqrt(1 - 0.9 anisotropy): the reflected spread widens along x and narrows along y, their product kept."""
    rng = np.random.default_rng(11)
    u = rng.random((50_000, 3), dtype=np.float32)
    spread = {}
    for anisotropy in (0.0, 0.9):
        metal = dict(kind="principled", base_color=(1, 1, 1), metallic=1.0, roughness=0.3, anisotropy=anisotropy)
        dirs, _, _, flags = probes.bsdf_sample(metal, [0.0, 0.0, 1.0], u)
        spread[anisotropy] = np.abs(dirs[flags == 1][:, :2]).mean(axis=0)
    iso, aniso = spread[0.0], spread[0.9]
    assert iso[0] == pytest.approx(iso[1], rel=0.03)
    aspect = math.sqrt(1 - 0.9 * 0.9)
    assert aniso[0] / aniso[1] == pytest.approx(1 / aspect ** 2, rel=0.15)
    assert aniso[0] > 1.5 * iso[0] and aniso[1] < 0.7 * iso[1]


@pytest.mark.parametrize("anisotropy", [0.5, 1.0])
def test_anisotropic_metal_is_compensated_at_its_isotropic_roughness(anisotropy):
    """Cycles reads the energy tables at the isotropic roughness of the alphas' product (after clamping
    them to 1): only an approximation for a stretched lobe, so a white anisotropic metal keeps 0.8-1.04
    of the light (this model: 0.80 at roughness 1, anisotropy 1, near normal incidence), never less
    than single scattering and never much more than 1."""
    for roughness in (0.3, 1.0):
        metal = dict(kind="principled", base_color=(1, 1, 1), metallic=1.0, roughness=roughness, anisotropy=anisotropy)
        for theta_o in (0.2, 1.0, 1.3):
            single = albedo(metal, theta_o, multiscatter=False).max()
            multi = albedo(metal, theta_o).max()
            assert single <= multi <= 1.05 and multi > 0.78, (roughness, theta_o, single, multi)


@pytest.mark.parametrize("name", ["rough mirror", "principled metal", "anisotropic mirror"])
def test_reflection_is_reciprocal(name):
    """Single-scattering GGX reflection is reciprocal. What cudapt adds to match Cycles is not, as in
    Cycles: Multiscatter GGX scales a lobe by its missing energy at wo, and the Principled diffuse base is
    weighed by 1 - the specular layer's albedo at wo (so plastic and mixes are left out here)."""
    material = dict(MATERIALS[name], roughness=0.4)
    rng = np.random.default_rng(5)
    a = to_dirs(rng.uniform(0.05, 1, 200), rng.uniform(0, 2 * np.pi, 200))
    b = to_dirs(rng.uniform(0.05, 1, 200), rng.uniform(0, 2 * np.pi, 200))

    def f(wo, wi):  # f(wo, wi) with the cosine divided out
        return probes.bsdf_eval(material, list(map(float, wo)), wi[None], True, "exact", False)[0][0] / wi[2]

    f_ab = np.array([f(x, y) for x, y in zip(a, b)])
    f_ba = np.array([f(y, x) for x, y in zip(a, b)])
    np.testing.assert_allclose(f_ab, f_ba, rtol=2e-3, atol=1e-6)


def test_smooth_lobes_are_exact_mirror_and_snell():
    wo = direction(0.6)
    reflectance = probes.fresnel(math.cos(0.6), 1.5, "exact")
    u = np.array([[0.5 * reflectance, 0.5, 0.5], [0.9, 0.5, 0.5]], np.float32)  # below F: reflect
    glass = dict(kind="dielectric", ior=1.5, roughness=0.0, base_color=(1, 1, 1))
    (reflected, refracted), w, _, flags = probes.bsdf_sample(glass, wo, u, True)
    assert list(flags) == [2, 2]
    np.testing.assert_allclose(reflected, [-wo[0], 0, wo[2]], atol=1e-6)
    assert math.sin(math.acos(-refracted[2])) == pytest.approx(math.sin(0.6) / 1.5, rel=1e-5)
    # R + T = 1: over u the lobe is reflected with probability F, each carrying weight 1.
    n = 20_000
    dd, ww, _, _ = probes.bsdf_sample(glass, wo,
                                      np.random.default_rng(1).random((n, 3), dtype=np.float32), True)
    assert (dd[:, 2] > 0).mean() == pytest.approx(reflectance, abs=4 * math.sqrt(reflectance / n))
    np.testing.assert_allclose(ww, 1.0, rtol=1e-6)
