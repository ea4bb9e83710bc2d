"""Fresnel and the scatter routine of every material kind, through the shared code."""
import math

import numpy as np
import pytest

from cudapt._core import probes


def test_fresnel_normal_incidence_and_brewster():
    for eta in (1.0001, 1.33, 1.5, 2.4, 4.0):
        r0 = ((eta - 1) / (eta + 1)) ** 2
        assert probes.fresnel(1.0, eta, "exact") == pytest.approx(r0, rel=1e-5)
        assert probes.fresnel(1.0, eta, "schlick") == pytest.approx(r0, rel=1e-5)
    # At Brewster's angle p-polarised reflection vanishes: F = Rs / 2.
    eta = 1.5
    theta_b = math.atan(eta)
    cos_i = math.cos(theta_b)
    cos_t = math.cos(math.asin(math.sin(theta_b) / eta))
    rs = ((cos_i - eta * cos_t) / (cos_i + eta * cos_t)) ** 2
    assert probes.fresnel(cos_i, eta, "exact") == pytest.approx(rs / 2, rel=1e-4)


def test_schlick_close_to_exact_and_one_at_grazing():
    # Schlick is within about 0.04 of the exact reflectance of glass at every angle.
    for cos_i in np.linspace(0.01, 1.0, 100):
        exact = probes.fresnel(float(cos_i), 1.5, "exact")
        schlick = probes.fresnel(float(cos_i), 1.5, "schlick")
        assert abs(exact - schlick) < 0.04
    assert probes.fresnel(1e-7, 1.5, "exact") == pytest.approx(1.0, abs=1e-5)


def test_total_internal_reflection():
    eta = 1 / 1.5  # leaving glass
    critical = math.asin(eta)
    beyond = math.cos(critical + 0.05)
    assert probes.fresnel(beyond, eta, "exact") == 1.0
    assert probes.fresnel(beyond, eta, "schlick") == 1.0
    inside = math.cos(critical - 0.2)
    assert probes.fresnel(inside, eta, "exact") < 1.0
    # scatter: from inside glass past the critical angle every sample reflects.
    theta = critical + 0.1
    wo = [math.sin(theta), 0.0, math.cos(theta)]
    for u in (0.0, 0.5, 0.999):
        d, w, transmitted = probes.scatter("dielectric", [1, 1, 1], [1, 1, 1], 1.5, wo, [0, 0, 1], False,
                                           [u, 0.5, 0.5], "exact")
        assert not transmitted
        assert d == pytest.approx((-wo[0], 0.0, wo[2]), abs=1e-6)


def test_mirror_reflects_with_tint():
    wo = np.array([0.6, 0.0, 0.8])
    d, w, t = probes.scatter("mirror", [0.1, 0.1, 0.1], [0.9, 0.5, 0.2], 1.5, wo.tolist(), [0, 0, 1], True,
                             [0.3, 0.3, 0.3], "exact")
    assert d == pytest.approx((-0.6, 0.0, 0.8), abs=1e-6)
    assert w == pytest.approx((0.9, 0.5, 0.2))


def test_refraction_obeys_snell_and_weights_sum_to_one():
    theta_i = math.radians(40)
    wo = [math.sin(theta_i), 0.0, math.cos(theta_i)]
    # u[0] above the reflectance: transmitted.
    d, w, transmitted = probes.scatter("dielectric", [1, 1, 1], [1, 1, 1], 1.5, wo, [0, 0, 1], True,
                                       [0.999, 0.5, 0.5], "exact")
    assert transmitted
    sin_t = math.hypot(d[0], d[1])
    assert sin_t == pytest.approx(math.sin(theta_i) / 1.5, rel=1e-5)
    assert d[2] < 0 and d[0] < 0  # through the surface, on the far side of the normal
    # R + T = 1: the fraction of reflected samples over a uniform u[0] is the Fresnel reflectance.
    us = np.linspace(0, 1, 2001, endpoint=False)
    reflected = sum(1 for u in us if not probes.scatter("dielectric", [1, 1, 1], [1, 1, 1], 1.5, wo, [0, 0, 1],
                                                         True, [float(u), 0.5, 0.5], "exact")[2])
    assert reflected / len(us) == pytest.approx(probes.fresnel(math.cos(theta_i), 1.5, "exact"), abs=1e-3)


def test_diffuse_cosine_distribution_and_energy():
    rng = np.random.default_rng(0)
    cos = []
    for u in rng.random((4000, 3)):
        d, w, t = probes.scatter("diffuse", [0.7, 0.5, 0.3], [1, 1, 1], 1.5, [0, 0, 1], [0, 0, 1], True,
                                 u.tolist(), "exact")
        assert w == pytest.approx((0.7, 0.5, 0.3))  # f cos / pdf = albedo <= 1: conserves energy
        assert np.linalg.norm(d) == pytest.approx(1.0, abs=1e-5)
        cos.append(d[2])
    # For a cosine-weighted hemisphere E[cos] = 2/3, E[cos^2] = 1/2.
    cos = np.array(cos)
    assert cos.min() >= 0
    assert cos.mean() == pytest.approx(2 / 3, abs=0.01)
    assert (cos ** 2).mean() == pytest.approx(0.5, abs=0.01)


def test_emission_material_does_not_scatter():
    assert probes.scatter("emission", [1, 1, 1], [1, 1, 1], 1.5, [0, 0, 1], [0, 0, 1], True, [0.5] * 3,
                          "exact") is None
