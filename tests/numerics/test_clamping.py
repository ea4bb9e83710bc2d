"""Cycles' Clamping: light gathered at a path's first surface (or seen directly) is limited by
clamp_direct, later light by clamp_indirect, each contribution by its channel sum against three times
the setting; 0 leaves the image bit for bit as it was."""
import numpy as np
import pytest

from tests.numerics.test_transparent_shadows import direct_light, floor_under


def lit_floor(sky=0.0):
    desc = floor_under([])
    desc.world.color = (sky, sky, sky)
    return desc


def test_direct_clamp_limits_the_first_surfaces_light_sample():
    bare = direct_light(lit_floor())  # a sun on a diffuse floor: the same light sample everywhere
    limit = bare.sum() / 3 / 2
    clamped = direct_light(lit_floor(), clamp_direct=limit)
    np.testing.assert_allclose(clamped, bare / 2, rtol=1e-5)
    assert np.array_equal(direct_light(lit_floor(), clamp_indirect=limit), bare)  # first-surface light: direct


def test_indirect_clamp_limits_light_after_the_first_surface():
    """A half-transparent card over the floor: the sun through it lights the floor directly, and the floor's
    light comes back off the card's underside (light after the first surface)."""
    from tests.conftest import render
    from tests.numerics.test_transparent_shadows import card
    desc = floor_under([card("ceiling", 0.5)])
    desc.lights[0].power = 100.0
    kw = dict(width=8, height=8, samples=64, max_depth=4, seed=2)
    plain, _ = render(desc, **kw)
    assert np.array_equal(render(desc, clamp_direct=0.0, clamp_indirect=0.0, **kw)[0], plain)
    clamped, _ = render(desc, clamp_indirect=0.05, **kw)
    kw["max_depth"] = 2
    direct_only, _ = render(desc, **kw)
    assert np.array_equal(render(desc, clamp_indirect=0.05, **kw)[0], direct_only)  # nothing indirect to clamp
    # Direct light is kept; what comes after the first surface shrinks but does not vanish.
    assert direct_only[..., :3].mean() < clamped[..., :3].mean() < 0.99 * plain[..., :3].mean()


@pytest.mark.parametrize("name", ["clamp_direct", "clamp_indirect"])
def test_clamps_refuse_negative_values(name):
    from cudapt import native
    with pytest.raises(Exception, match=name):
        native.settings_for(lit_floor(), **{name: -1.0})
