"""Image textures: UV lookup with bilinear filtering and Blender's wrap modes, on base colour,
roughness and metallic; only used textures count; bad texture input."""
import json

import numpy as np
import pytest

from cudapt import _core, native, scene_json, transforms
from cudapt.scene import Instance, Material, Mesh, SceneDescription, Texture, World
from tests.conftest import camera_looking_at, render

CHECKER = np.array([[[1, 0, 0, 1], [0, 1, 0, 1]], [[0, 0, 1, 1], [1, 1, 1, 1]]], np.float32)  # row 0 at the top


def textured_quad(wrap="repeat", uv_scale=1.0):
    """A unit quad exactly filling the view (half-width 0.5 at distance 3), a 2x2 checker on it, under a
    white world, seen straight on."""
    quad = Mesh("quad", np.array([[-0.5, -0.5, 0], [0.5, -0.5, 0], [0.5, 0.5, 0], [-0.5, 0.5, 0]], np.float32),
                np.array([[0, 1, 2], [0, 2, 3]], np.int32))
    uv = np.array([[0, 0], [1, 0], [1, 1], [0, 1]], np.float32) * uv_scale
    quad.uvs = uv[quad.indices]
    return SceneDescription(
        meshes=[quad], textures=[Texture("checker", CHECKER, wrap)],
        materials=[Material("paint", base_color=(0.5, 0.5, 0.5), textures={"base_color": 0})],
        instances=[Instance("quad", 0, np.eye(4), [0])],
        camera=camera_looking_at((0, 0, 3), (0, 0, 0), up=(0, 1, 0), half_fov_deg=float(np.degrees(np.arctan(1 / 6)))),
        world=World(color=(1, 1, 1)))


def test_base_color_texture_shows_its_texels():
    # BSDF sampling alone in a white furnace: a diffuse texel of albedo a shows exactly a.
    image, _ = render(textured_quad(), width=42, height=42, samples=4, max_depth=2, next_event_estimation=False,
                      anti_aliasing=False)
    # Pixels 10 and 31 of 42 see UV 0.25 and 0.75: texel centres, where bilinear filtering gives the texel.
    for (y, x), colour in {(10, 10): (1, 0, 0), (10, 31): (0, 1, 0), (31, 10): (0, 0, 1), (31, 31): (1, 1, 1)}.items():
        np.testing.assert_allclose(image[y, x, :3], colour, atol=1e-4)
    assert np.all(np.isfinite(image))


@pytest.mark.parametrize("wrap, expected", [("repeat", (0, 1, 0)), ("extend", (0, 1, 0)), ("clip", (0, 0, 0)),
                                            ("mirror", (0, 0, 1))])
def test_wrap_modes(wrap, expected):
    # UVs over [0, 2]; pixel (5, 38) of 44 sees UV (1.75, 1.75): texel column 3 and row -2 of a 2x2
    # image (row 0 at the top). Repeat: column 1, row 0 (green); extend: the edge, the same texel;
    # clip: nothing (black); mirror: column 0, row 1 (blue).
    image, _ = render(textured_quad(wrap, uv_scale=2.0), width=44, height=44, samples=4, max_depth=2,
                      next_event_estimation=False, anti_aliasing=False)
    np.testing.assert_allclose(image[5, 38, :3], expected, atol=1e-4)


def test_roughness_and_metallic_textures_change_the_material():
    desc = textured_quad()
    desc.materials = [Material("metal", kind="principled", base_color=(0.9, 0.9, 0.9), roughness=0.0, metallic=0.0,
                               textures={"metallic": 1, "roughness": 1})]
    desc.textures.append(Texture("half", np.full((2, 2, 4), 0.5, np.float32)))
    plain = textured_quad()
    plain.materials = [Material("metal", kind="principled", base_color=(0.9, 0.9, 0.9), roughness=0.5, metallic=0.5)]
    a, _ = render(desc, width=16, height=16, samples=64, max_depth=3)
    b, _ = render(plain, width=16, height=16, samples=64, max_depth=3)
    # A uniform 0.5 texture equals the constants 0.5.
    assert a[..., :3].mean() == pytest.approx(b[..., :3].mean(), rel=0.03)


def test_only_used_textures_count():
    desc = textured_quad()
    desc.textures.append(Texture("unused", CHECKER))
    assert native.build(desc).used_textures() == [True, False]


def test_bad_textures():
    scene = _core.Scene()
    with pytest.raises(_core.SceneError, match="texture 'x': unknown wrap 'spiral'"):
        scene.add_texture("x", CHECKER, "spiral")
    with pytest.raises(_core.SceneError, match="texture index 3 out of range"):
        scene.add_material("m", "diffuse", textures={"base_color": 3})
    with pytest.raises(_core.SceneError, match="unknown texture slot 'bump'"):
        scene.add_material("m", "diffuse", textures={"bump": 0})


def test_json_textures_load_warn_and_round_trip(tmp_path):
    from PIL import Image
    Image.fromarray(np.array([[[255, 0, 0], [0, 255, 0]], [[0, 0, 255], [255, 255, 255]]], np.uint8)).save(tmp_path / "c.png")
    data = {"Materials": {"paint": {"TYPE": "Diffuse", "TEXTURE": "c.png", "TEXTURE_WRAP": "mirror"},
                          "lost": {"TYPE": "Diffuse", "TEXTURE": "missing.png"}},
            "Camera": {"RES": [8, 8], "FOVY": 20, "ITERATIONS": 2, "DEPTH": 2, "EYE": [0, 0, 3], "LOOKAT": [0, 0, 0],
                       "UP": [0, 1, 0]},
            "Objects": [{"TYPE": "quad", "MATERIAL": "paint", "TRANS": [0, 0, 0], "ROTAT": [90, 0, 0], "SCALE": [1, 1, 1]},
                        {"TYPE": "cube", "MATERIAL": "lost", "TRANS": [3, 0, 0], "ROTAT": [0, 0, 0], "SCALE": [1, 1, 1]}]}
    (tmp_path / "s.json").write_text(json.dumps(data))
    with pytest.warns(Warning, match="missing.png"):
        desc = scene_json.load(str(tmp_path / "s.json"))
    assert len(desc.textures) == 1 and desc.textures[0].wrap == "mirror"
    assert desc.materials[0].textures == {"base_color": 0} and desc.materials[1].textures == {}
    np.testing.assert_allclose(desc.textures[0].image[0, 0], (1, 0, 0), atol=1e-6)  # sRGB decoded, row 0 at the top
    scene_json.write(desc, str(tmp_path / "back.json"))
    back = scene_json.load(str(tmp_path / "back.json"))
    np.testing.assert_allclose(back.textures[0].image[..., :3], desc.textures[0].image[..., :3], atol=1e-6)
    assert back.materials[0].textures == {"base_color": 0}
    image, _ = render(back, width=8, height=8, samples=2)
    assert np.all(np.isfinite(image))


@pytest.mark.parametrize("strength", [1.0, 0.5])
def test_tangent_space_normal_map_bends_the_shading_normal(strength):
    # A sun 60 degrees off the quad's normal, towards +x (the direction of increasing u); a constant
    # normal map tilting the normal 30 degrees towards +x: cos 30 instead of cos 60 of direct light.
    from cudapt.scene import Light
    tilt = np.radians(30)
    mapped = np.array([np.sin(tilt), 0.0, np.cos(tilt)])
    texel = np.concatenate([(mapped + 1) / 2, [1.0]]).astype(np.float32)
    desc = textured_quad()
    desc.world = World()
    desc.textures = [Texture("normals", np.tile(texel, (2, 2, 1)))]
    desc.materials = [Material("bumpy", base_color=(0.5, 0.5, 0.5), textures={"normal": 0}, normal_strength=strength)]
    sun = np.radians(60)
    towards = np.array([np.sin(sun), 0.0, np.cos(sun)])
    desc.lights = [Light("sun", "sun", to_world=transforms.look_at((0, 0, 0), -towards, (0, 1, 0)), power=2.0)]
    image, _ = render(desc, width=8, height=8, samples=1, max_depth=2, anti_aliasing=False)
    n = np.array([0.0, 0.0, 1.0]) + strength * (mapped - np.array([0.0, 0.0, 1.0]))
    n /= np.linalg.norm(n)
    expected = 0.5 / np.pi * 2.0 * float(n @ towards)
    np.testing.assert_allclose(image[2:6, 2:6, :3], expected, rtol=1e-4)
