"""The extension zip: built with Blender's own builder, installed into a fresh bpy's user repository
and enabled with nothing else installed (the cudapt of this environment is hidden from it), it
renders; disabling and removing it leaves nothing behind."""
import os
import subprocess
import sys
import textwrap
import zipfile

import pytest

from tests.conftest import ROOT

INSTALL_AND_RENDER = textwrap.dedent('''
    import importlib.machinery, os, sys, sysconfig
    site = sysconfig.get_paths()["purelib"]
    class HideInstalledCudapt:
        """Finds 'cudapt' and 'pyoidn' anywhere but this environment's site-packages: only the bundled
        wheels count."""
        @staticmethod
        def find_spec(name, path=None, target=None):
            if name not in ("cudapt", "pyoidn"):
                return None
            return importlib.machinery.PathFinder.find_spec(name, [p for p in sys.path if p != site])
    sys.meta_path.insert(0, HideInstalledCudapt)
    import bpy, addon_utils
    bpy.ops.extensions.package_install_files(filepath=sys.argv[1], repo="user_default", enable_on_install=True)
    import cudapt
    assert not cudapt.__file__.startswith(site), cudapt.__file__
    assert bpy.context.scene.cudapt.denoise  # Cycles' default: the bundled denoiser runs in the render below
    import pyoidn
    assert not pyoidn.__file__.startswith(site), pyoidn.__file__
    scene = bpy.context.scene
    scene.render.engine = "CUDAPT"
    scene.render.resolution_x, scene.render.resolution_y = 16, 16
    scene.cudapt.samples = 1
    scene.render.filepath = sys.argv[2]
    bpy.ops.render.render(write_still=True)
    for _ in range(2):
        addon_utils.disable("bl_ext.user_default.cudapt")
        assert not hasattr(bpy.types.Scene, "cudapt")
        addon_utils.enable("bl_ext.user_default.cudapt")
        assert hasattr(bpy.types.Scene, "cudapt")
    bpy.ops.extensions.package_uninstall(repo_index=0, pkg_id="cudapt")
    print("OK", cudapt.__file__)
''')


# The wheel reuses setup.sh's build folder; where that cannot be (an install with build isolation), it
# compiles the CUDA code for four architectures, which takes two cores well over the default limit.
pytestmark = pytest.mark.timeout(2400)


@pytest.fixture(scope="module")
def extension_zip():
    r = subprocess.run([sys.executable, os.path.join(ROOT, "scripts", "build_extension.py")], capture_output=True,
                       text=True, timeout=1800)
    assert r.returncode == 0, r.stderr[-3000:]
    return r.stdout.strip().splitlines()[-1]


def test_zip_holds_manifest_init_and_wheels(extension_zip):
    with zipfile.ZipFile(extension_zip) as z:
        names = z.namelist()
        manifest = z.read("blender_manifest.toml").decode()
    assert "__init__.py" in names and "LICENSE" in names
    assert {n.split("/")[0] for n in names} == {"__init__.py", "LICENSE", "blender_manifest.toml", "wheels"}
    assert 'id = "cudapt"' in manifest and 'blender_version_min = "4.2.0"' in manifest
    assert 'blender_version_max = "5.1.0"' in manifest and 'platforms = ["linux-x64"]' in manifest
    assert 'license = ["SPDX:GPL-3.0-or-later"]' in manifest
    assert 'tags = ["Render"]' in manifest and 'copyright = ["2026 cudapt developers"]' in manifest
    wheels = [n for n in names if n.startswith("wheels/")]
    assert any(w.startswith("wheels/cudapt-") and "manylinux_2_35_x86_64" in w for w in wheels), wheels
    assert not [w for w in wheels if w.split("/")[1].lower().startswith(("pillow", "imagecodecs"))], wheels
    assert any(n.startswith("wheels/cudapt-") and "cp311" in n for n in wheels)
    assert any("openexr" in n for n in wheels)
    assert any(n.startswith("wheels/pyoidn-") for n in wheels) and any(n.startswith("wheels/cffi-") for n in wheels)


def test_installs_and_renders_in_a_fresh_blender(extension_zip, tmp_path):
    env = dict(os.environ, BLENDER_USER_RESOURCES=str(tmp_path / "user"))
    out = str(tmp_path / "render.png")
    r = subprocess.run([sys.executable, "-c", INSTALL_AND_RENDER, extension_zip, out], capture_output=True,
                       text=True, timeout=900, env=env)
    assert r.returncode == 0 and "OK" in r.stdout, (r.stdout[-2000:], r.stderr[-3000:])
    assert os.path.getsize(out) > 0
