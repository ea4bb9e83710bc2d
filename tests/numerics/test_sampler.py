"""The Owen-scrambled Sobol sampler against independent numbers: unbiased, deterministic, and less
noise at low sample counts where the integrand is smooth."""
import math
import os
import sys

import numpy as np
import pytest

from cudapt._core import probes
from tests.numerics.test_lights import ALBEDO, lamp, plane_scene
from tests.conftest import render


def disk_lit(sampler, samples, seed=0):
    # Every pixel estimates the same irradiance from a disk light: pi L r^2 / (r^2 + d^2).
    power, r, d = 50.0, 0.5, 1.0
    image, _ = render(plane_scene(lamp("ellipse", d, power=power, size=(2 * r, 2 * r))), width=32, height=32,
                      samples=samples, max_depth=2, sampler=sampler, seed=seed)
    expected = ALBEDO / math.pi * math.pi * power / (math.pi * math.pi * r * r) * r * r / (r * r + d * d)
    return image[..., 0], expected


@pytest.mark.parametrize("samples, ratio", [(4, 0.6), (16, 0.3)])
def test_sobol_is_unbiased_and_less_noisy(samples, ratio):
    sobol, expected = disk_lit("sobol", samples)
    independent, _ = disk_lit("independent", samples)
    assert sobol.mean() == pytest.approx(expected, rel=0.01)
    assert independent.mean() == pytest.approx(expected, rel=0.02)
    # Per-pixel error: scrambled-net light samples converge faster than independent ones (Owen: variance
    # O(N^-3 log N) for a smooth integrand against N^-1), so the gain grows with the sample count.
    assert np.mean((sobol - expected) ** 2) < ratio * np.mean((independent - expected) ** 2)


def test_sobol_is_deterministic_and_seeded():
    a, _ = disk_lit("sobol", 4, seed=1)
    b, _ = disk_lit("sobol", 4, seed=1)
    c, _ = disk_lit("sobol", 4, seed=2)
    assert np.array_equal(a, b) and not np.array_equal(a, c)


def test_sobol_points_are_stratified_per_pixel():
    # The first 16 points of one pixel's 2D group fill the 16 cells of a 4x4 grid once each (an
    # Owen-scrambled (0, 2)-sequence), while independent numbers leave cells empty.
    pts = np.array([[probes.rng_uniform(3, 5, s, 0, 1, 4, "sobol"), probes.rng_uniform(3, 5, s, 0, 1, 5, "sobol")]
                    for s in range(16)])
    cells = {(int(x * 4), int(y * 4)) for x, y in pts}
    assert len(cells) == 16
    assert np.all((pts >= 0) & (pts < 1))


def utilhash(a):
    """The CIS 565 seed's integer hash, written out again here to check the core's."""
    m = 0xFFFFFFFF
    for add, shift, left, xor_first in ((0x7ED55D16, 12, True, False), (0xC761C23C, 19, False, True),
                                        (0x165667B1, 5, True, False), (0xD3A2646C, 9, True, None),
                                        (0xFD7046C5, 3, True, False), (0xB55A4F09, 16, False, True)):
        shifted = (a << shift) & m if left else a >> shift
        if xor_first is None:  # (a + c) ^ (a << s)
            a = ((a + add) & m) ^ shifted
        elif xor_first:        # (a ^ c) ^ (a >> s)
            a = (a ^ add) ^ shifted
        else:                  # (a + c) + (a << s)
            a = (a + add + shifted) & m
    return a


def test_cis565_seeding_is_the_seeds_formula():
    # thrust::default_random_engine (minstd_rand, 48271 x mod 2^31 - 1) seeded with
    # utilhash((1 << 31) | (depth << 22) | iter) ^ utilhash(index); each dimension is the next draw.
    width, x, y, iteration, depth = 16, 5, 3, 7, 2
    seed = utilhash((1 << 31) | (depth << 22) | iteration) ^ utilhash(y * width + x)
    state = seed % 2147483647 or 1
    for dim in range(4):
        state = state * 48271 % 2147483647
        got = probes.rng_uniform(x, y, iteration, 0, depth, dim, "cis565", width)
        assert got == pytest.approx((state - 1) / 2147483646, abs=1e-7)


@pytest.mark.parametrize("sampler", ["cis565", "cis565_fasthash"])
def test_cis565_samplers_are_unbiased_and_deterministic(sampler):
    image, expected = disk_lit(sampler, 16)
    assert image.mean() == pytest.approx(expected, rel=0.02)
    again, _ = disk_lit(sampler, 16)
    assert np.array_equal(image, again)


sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "scripts"))
from make_sobol import POLYNOMIALS, directions  # noqa: E402

M32 = 0xFFFFFFFF
# Sobol's generator matrices as the generator script defines them (not the core's byte tables).
SOBOL_MATRICES = [[1 << (31 - k) for k in range(32)]] + [directions(*p) for p in POLYNOMIALS]


def pcg_hash(v):
    state = (v * 747796405 + 2891336453) & M32
    word = (((state >> ((state >> 28) + 4)) ^ state) * 277803737) & M32
    return (word >> 22) ^ word


def reverse_bits(v):
    return int(f"{v:032b}"[::-1], 2)


def laine_karras(x, seed):
    x ^= (x * 0x3D20ADEA) & M32
    x = (x + seed) & M32
    x = (x * ((seed >> 16) | 1)) & M32
    x ^= (x * 0x05526C56) & M32
    x ^= (x * 0x53A22864) & M32
    return x


def sobol_owen(x, y, sample, seed, bounce, dim):
    """rng.h's Sobol-Burley point written out from its definition: the direction numbers of the
    generator script (not the core's table), the sample index shuffled and the digits scrambled per
    pixel and 4D group."""
    pixel = pcg_hash(x ^ pcg_hash(y ^ pcg_hash(seed)))
    group_seed = pcg_hash(pixel ^ pcg_hash(((bounce << 3) ^ (dim >> 2)) & M32))
    index = reverse_bits(laine_karras(reverse_bits(sample), group_seed))
    c = dim & 3
    point = 0
    for k in range(32):
        if (index >> k) & 1:
            point ^= SOBOL_MATRICES[c][k]
    scrambled = reverse_bits(laine_karras(reverse_bits(point), pcg_hash(group_seed ^ (c + 1))))
    return (scrambled >> 8) / 16777216.0


def test_sobol_points_follow_their_definition():
    # Every dimension of a bounce's three groups, pixels and samples spread over the index's bits.
    rng = np.random.default_rng(7)
    for _ in range(200):
        x, y, seed = (int(v) for v in rng.integers(0, 4096, 3))
        sample, bounce, dim = int(rng.integers(0, 1 << 20)), int(rng.integers(0, 12)), int(rng.integers(0, 12))
        assert probes.rng_uniform(x, y, sample, seed, bounce, dim, "sobol") == sobol_owen(x, y, sample, seed, bounce, dim)
