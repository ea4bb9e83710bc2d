"""Shadow rays through see-through surfaces (shadow.h): a sun lights a floor through cards whose
programs mix a Transparent closure with an opaque one, so the floor's direct light is the sun's times the
product of the cards' transparencies, up to the transparent bounce limit; an opaque card still blocks."""
import numpy as np
import pytest

from cudapt.scene import Instance, Light, Material, SceneDescription, World
from cudapt.shader_program import Instruction, ShaderProgram
from tests.conftest import camera_looking_at, render

WHITE = (1.0, 1.0, 1.0)


def card(name, transparency, tint=WHITE):
    """A diffuse card that lets `transparency` of the light through, tinted (a Mix Shader's closures)."""
    return Material(name, program=ShaderProgram([
        Instruction("transparent", [(transparency,), tint], []),
        Instruction("diffuse", [(1.0 - transparency,), (0.5, 0.5, 0.5), None], [])]))


def quad(name, z, material, size=4.0):
    m = np.diag([size, size, 1.0, 1.0])
    m[2, 3] = z
    # Cards are hidden from the camera, so the image is the floor alone.
    return Instance(name, "quad", m, [material], visible_camera=z == 0.0)


def floor_under(cards):
    """The floor (looked at from above) under a straight-down sun, the cards stacked between."""
    materials = [Material("floor", base_color=(0.8, 0.8, 0.8))] + [c for c in cards]
    instances = [quad("floor", 0.0, 0)] + [quad(c.name, 1.0 + 0.2 * k, k + 1) for k, c in enumerate(cards)]
    return SceneDescription(materials=materials, instances=instances,
                            lights=[Light("sun", "sun", power=3.0)],
                            camera=camera_looking_at((0, -0.01, 3), (0, 0, 0), half_fov_deg=10),
                            world=World(color=(0.0, 0.0, 0.0)))


def direct_light(desc, **settings):
    # Two segments: the camera ray and the floor's light sample; nothing scattered adds light.
    image, _ = render(desc, width=8, height=8, samples=4, max_depth=2, **settings)
    return image[..., :3].mean(axis=(0, 1))


def test_cards_let_through_the_product_of_their_transparencies():
    bare = direct_light(floor_under([]))
    assert bare.mean() > 0.5
    one = direct_light(floor_under([card("half", 0.5)]))
    np.testing.assert_allclose(one / bare, 0.5, rtol=1e-5)
    tinted = direct_light(floor_under([card("half", 0.5), card("amber", 0.8, (1.0, 0.5, 0.25))]))
    np.testing.assert_allclose(tinted / bare, 0.5 * 0.8 * np.array([1.0, 0.5, 0.25]), rtol=1e-5)


def test_an_opaque_card_blocks_and_a_clear_one_does_not():
    bare = direct_light(floor_under([]))
    assert np.all(direct_light(floor_under([card("clear", 1.0)])) == bare)
    opaque = Material("opaque", base_color=(0.5, 0.5, 0.5))
    assert np.all(direct_light(floor_under([card("half", 0.5), opaque])) == 0.0)


@pytest.mark.parametrize("limit, expected", [(0, 0.0), (1, 0.0), (2, 0.25), (3, 0.25)])
def test_more_cards_than_the_transparent_bounce_limit_block(limit, expected):
    bare = direct_light(floor_under([]))
    two = direct_light(floor_under([card("a", 0.5), card("b", 0.5)]), max_transparent_bounces=limit)
    np.testing.assert_allclose(two / bare, expected, atol=1e-6)
