"""Builds the Blender extension zip: a thin extension whose __init__ imports cudapt from the bundled
cp311 wheel (plus the wheels Blender lacks), validated and zipped by Blender's own extension builder.

  python3 scripts/build_extension.py        # needs Python 3.11 and the bpy module (for blender_ext.py)
  -> dist/cudapt-<version>.zip; install it with Edit > Preferences > Get Extensions > Install from Disk.
"""
import glob
import importlib.util
import os
import shutil
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
STAGE = os.path.join(ROOT, "build", "extension")
DIST = os.path.join(ROOT, "dist")
# What Blender 4.2-5.0 does not bundle (it has numpy) and cudapt needs there: OpenEXR and tinyobjloader
# for File > Export > cudapt scene (EXR maps, OBJ meshes), and Intel Open Image Denoise (pyoidn, with the
# cffi it loads the library through) for the render denoiser Cycles' scenes switch on by default. Pillow
# and imagecodecs read and write the command line's images only, so Blender goes without them. Versions
# that work with its numpy 1.26.
BUNDLED = ["OpenEXR==3.5.3", "tinyobjloader==2.0.0rc13", "pyoidn==2.5.1.0", "cffi==2.0.0", "pycparser==2.23"]

# The oldest glibc the module built here runs on (glibc 2.34 symbols, GCC 12's libstdc++): older systems
# need the wheel built in a manylinux_2_28 toolchain.
MANYLINUX = "manylinux_2_35_x86_64"

MANIFEST = """schema_version = "1.0.0"
id = "cudapt"
version = "{version}"
name = "cudapt"
tagline = "Physically based CPU and CUDA path tracer"
maintainer = "cudapt developers"
type = "add-on"
tags = ["Render"]
copyright = ["2026 cudapt developers"]
blender_version_min = "4.2.0"
blender_version_max = "5.1.0"
license = ["SPDX:GPL-3.0-or-later"]
platforms = ["linux-x64"]
wheels = [
{wheels}
]

[permissions]
files = "Reads scenes, meshes and images; writes renders and exports"
"""

INIT = '''"""cudapt: registers the render engine from the bundled cudapt wheel."""


def register():
    import cudapt
    cudapt.register()


def unregister():
    import cudapt
    cudapt.unregister()
'''


def blender_ext() -> str:
    spec = importlib.util.find_spec("bpy")
    if spec is None:
        sys.exit("build_extension: needs the bpy module (pip install bpy==5.0.1) for Blender's extension builder")
    found = glob.glob(os.path.join(os.path.dirname(spec.origin), "*", "scripts", "addons_core", "bl_pkg", "cli",
                                   "blender_ext.py"))
    if not found:
        sys.exit("build_extension: blender_ext.py not found in the bpy package")
    return found[0]


def main() -> str:
    if sys.version_info[:2] != (3, 11):
        sys.exit("build_extension: Blender 4.2-5.0 run Python 3.11; build the wheel with Python 3.11")
    shutil.rmtree(STAGE, ignore_errors=True)
    wheels = os.path.join(STAGE, "wheels")
    os.makedirs(wheels)
    built = os.path.join(ROOT, "build", "extension_wheel")
    shutil.rmtree(built, ignore_errors=True)
    subprocess.run([sys.executable, "-m", "pip", "wheel", "-q", "--no-deps", "--no-build-isolation", "-w", built, ROOT],
                   check=True)
    # The manylinux tag that says which glibc the module needs (auditwheel reads its symbol versions) and
    # the shared libraries it needs beyond the policy's, grafted in: Embree and its TBB (the CUDA runtime
    # is linked statically).
    subprocess.run([sys.executable, "-m", "auditwheel", "repair", "--only-plat", "--plat", MANYLINUX, "-w", wheels,
                    *glob.glob(os.path.join(built, "cudapt-*.whl"))], check=True, capture_output=True)
    subprocess.run([sys.executable, "-m", "pip", "download", "-q", "--no-deps", "--only-binary=:all:",
                    "--python-version", "3.11", "--implementation", "cp", "--platform", "manylinux_2_28_x86_64",
                    "--platform", "manylinux_2_17_x86_64", "--platform", "manylinux2014_x86_64", "-d", wheels,
                    *BUNDLED], check=True)
    names = sorted(os.listdir(wheels))
    version = next(n for n in names if n.startswith("cudapt-")).split("-")[1]
    with open(os.path.join(STAGE, "blender_manifest.toml"), "w") as f:
        f.write(MANIFEST.format(version=version, wheels="\n".join(f'  "./wheels/{n}",' for n in names)))
    with open(os.path.join(STAGE, "__init__.py"), "w") as f:
        f.write(INIT)
    shutil.copy(os.path.join(ROOT, "LICENSE"), STAGE)
    os.makedirs(DIST, exist_ok=True)
    out = os.path.join(DIST, f"cudapt-{version}.zip")
    subprocess.run([sys.executable, blender_ext(), "build", "--source-dir", STAGE, "--output-filepath", out],
                   check=True)
    print(out)
    return out


if __name__ == "__main__":
    main()
