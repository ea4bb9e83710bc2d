"""Thin-film interference (core/include/cudapt/thin_film.h) against the optics it must reduce to: no
film, an index-matched film and an air film change nothing; a thick film sums its reflections without
interference; a quarter-wave film is an anti-reflection coating; every reflectance stays in [0, 1]."""
import numpy as np
import pytest

from cudapt import _core

film = _core.probes.thin_film
fresnel = lambda cos_i, eta: _core.probes.fresnel(cos_i, eta, "exact")


@pytest.mark.parametrize("cos_i", [1.0, 0.6, 0.2])
def test_films_that_change_nothing(cos_i):
    bare = fresnel(cos_i, 1.5)
    for thickness, film_ior in ((0.0, 1.33), (0.05, 1.6), (350.0, 1.5), (350.0, 1.0)):  # none, matched, air
        np.testing.assert_allclose(film(cos_i, 1.5, thickness, film_ior), (bare,) * 3, rtol=1e-4, atol=1e-6)


def test_a_thick_film_adds_its_reflections_without_interference():
    """Past the light's coherence length (20 um of path), R = R12 + T^2 R23 / (1 - R12 R23) at normal
    incidence, the same in every channel."""
    r12, r23 = ((1.33 - 1) / 2.33) ** 2, ((1.5 - 1.33) / 2.83) ** 2
    expected = r12 + (1 - r12) ** 2 * r23 / (1 - r12 * r23)
    np.testing.assert_allclose(film(1.0, 1.5, 20000.0, 1.33), (expected,) * 3, rtol=2e-3)


def test_a_quarter_wave_film_cancels_green_reflection():
    """n_f = sqrt(1.5) at a quarter of 550 nm: the classic anti-reflection coating; green falls far below
    the bare 4%, red and blue (off the design wavelength) stay above green."""
    n_f = 1.5 ** 0.5
    r, g, b = film(1.0, 1.5, 550.0 / (4 * n_f), n_f)
    assert g < 0.004 < fresnel(1.0, 1.5) and r > g and b > g


def test_a_metal_under_a_film_is_coloured_within_0_1():
    rng = np.random.default_rng(3)
    for _ in range(200):
        cos_i, thickness, film_ior = rng.uniform(0.01, 1.0), rng.uniform(0, 2000), rng.uniform(1.0, 2.5)
        f0 = rng.uniform(0.05, 1.0, 3)
        out = np.array([film(cos_i, rng.uniform(1.01, 2.5), thickness, film_ior),
                        film(cos_i, 1.5, thickness, film_ior, list(f0), list(rng.uniform(0.0, 1.0, 3) * f0))])
        assert np.all(np.isfinite(out)) and out.min() >= 0.0 and out.max() <= 1.0
    # no film: the metal's own F0 at normal incidence
    np.testing.assert_allclose(film(1.0, 1.5, 0.0, 1.33, [0.9, 0.6, 0.3], [0.95, 0.7, 0.4]), (0.9, 0.6, 0.3), rtol=1e-5)
