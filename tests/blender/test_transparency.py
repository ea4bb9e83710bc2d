"""Alpha and the Transparent BSDF as Cycles renders them: leaf cards over a floor under a point lamp,
their cut-outs and shadows (shadow rays evaluate the cards' shaders), the transparent bounce limit, an
"Is Shadow Ray" mix that casts no shadow, and a tinted Transparent BSDF. Each compared with Cycles in
8x8-pixel blocks (48x36, 256 spp; measured within 1.5% of Cycles block by block, 2.5% under the bounce limit)."""
import bpy
import numpy as np
import pytest

import blender_scenes
from tests.blender.conftest import render_to_array
from tests.blender.test_cycles_brightness import cycles_settings


def assert_blocks_match_cycles(tmp_path, scene, tolerance=0.03):
    scene.render.resolution_x, scene.render.resolution_y = 48, 36
    cycles_settings(scene, 256)
    reference = render_to_array(tmp_path, scene, engine="CYCLES", name="cycles")
    scene.cudapt.samples, scene.cudapt.device = 256, "CPU"
    ours = render_to_array(tmp_path, scene, name="cudapt")
    blocks = lambda image: image[:32, :48, :3].reshape(4, 8, 6, 8, 3).mean(axis=(1, 3, 4))
    ratio = blocks(ours) / blocks(reference)
    print(f"cudapt / Cycles: mean {ours.mean() / reference.mean():.4f}, blocks {ratio.min():.3f}-{ratio.max():.3f}")
    assert ours.mean() / reference.mean() == pytest.approx(1.0, abs=0.01)
    assert np.all(np.abs(ratio - 1.0) < tolerance), np.round(ratio, 3)


@pytest.mark.parametrize("alpha, layers", [("checker", 1), (0.5, 1), (0.3, 3)], ids=["checker", "half", "three_layers"])
def test_alpha_cards_and_their_shadows_match_cycles(tmp_path, alpha, layers):
    assert_blocks_match_cycles(tmp_path, blender_scenes.leaf_shadows(alpha=alpha, layers=layers))


def test_transparent_bounce_limit_matches_cycles(tmp_path):
    """Two cards under a limit of one: a camera ray ends at the surface after its first pass, and a
    shadow ray through both is blocked (Cycles' Transparent max bounces, followed from scene.cycles)."""
    scene = blender_scenes.leaf_shadows(alpha=0.3, layers=2)
    scene.cycles.transparent_max_bounces = 1
    assert scene.cudapt.transparent_bounces == 1
    assert_blocks_match_cycles(tmp_path, scene)


def _mix_into_leaf(second, fac=None, fac_socket=None):
    tree = bpy.data.materials["leaf"].node_tree
    mix = blender_scenes._mix_shaders(tree, tree.nodes["Principled BSDF"], second, fac_socket)
    if fac is not None:
        mix.inputs["Fac"].default_value = fac
    tree.links.new(mix.outputs[0], tree.nodes["Material Output"].inputs["Surface"])
    return tree


def test_is_shadow_ray_mix_casts_no_shadow_as_in_cycles(tmp_path):
    scene = blender_scenes.leaf_shadows(alpha=1.0)
    tree = bpy.data.materials["leaf"].node_tree
    path = tree.nodes.new("ShaderNodeLightPath")
    _mix_into_leaf(tree.nodes.new("ShaderNodeBsdfTransparent"), fac_socket=path.outputs["Is Shadow Ray"])
    assert_blocks_match_cycles(tmp_path, scene)


def test_tinted_transparent_bsdf_matches_cycles(tmp_path):
    scene = blender_scenes.leaf_shadows(alpha=1.0)
    tree = bpy.data.materials["leaf"].node_tree
    clear = tree.nodes.new("ShaderNodeBsdfTransparent")
    clear.inputs["Color"].default_value = (1.0, 0.3, 0.1, 1.0)
    _mix_into_leaf(clear, fac=0.7)
    assert_blocks_match_cycles(tmp_path, scene)


def test_transparent_film_sees_through_cut_outs_as_cycles(tmp_path):
    """Film > Transparent with the floor gone: alpha is the cards' coverage, their cut-outs and a
    half-transparent layer included (a camera ray that passes them and escapes leaves alpha 0)."""
    import OpenEXR
    scene = blender_scenes.leaf_shadows(alpha="checker", layers=1)
    bpy.data.objects.remove(bpy.data.objects["Floor"])
    bpy.data.objects["Leaf0"].scale = (2.5, 2.5, 1.0)  # filling most of the frame
    _mix_into_leaf(bpy.data.materials["leaf"].node_tree.nodes.new("ShaderNodeBsdfTransparent"), fac=0.4)
    scene.render.film_transparent = True
    scene.render.resolution_x, scene.render.resolution_y = 48, 36
    cycles_settings(scene, 64)
    scene.cudapt.samples, scene.cudapt.device = 64, "CPU"
    for engine in ("CYCLES", "CUDAPT"):
        scene.render.image_settings.color_mode = "RGBA"
        render_to_array(tmp_path, scene, engine=engine, name=engine)
    reference, ours = (OpenEXR.File(str(tmp_path / f"{n}.exr")).channels()["RGBA"].pixels[..., 3]
                       for n in ("CYCLES", "CUDAPT"))
    assert 0.1 < reference.mean() < 0.5 and reference.max() > 0.5
    assert ours.mean() == pytest.approx(reference.mean(), rel=0.02)
    assert np.abs(ours - reference).mean() < 0.03
