"""python -m cudapt render / info, end to end in a subprocess."""
import json
import os
import signal
import subprocess
import sys

import numpy as np
import pytest

import cudapt
from cudapt.image_io import read_image
from tests.conftest import SCENES


def run(*args, cwd=None):
    return subprocess.run([sys.executable, "-m", "cudapt", *args], capture_output=True, text=True, cwd=cwd,
                          timeout=300)


def test_render_writes_exr_and_png(tmp_path):
    out = tmp_path / "c.exr"
    r = run("render", os.path.join(SCENES, "cornell.json"), "-o", str(out), "--spp", "4", "--resolution", "40x30",
            "--device", "cpu", "--depth", "5", "--seed", "3", "--russian-roulette", "off")
    assert r.returncode == 0, r.stderr
    assert "40x30, 4 spp, depth 5" in r.stdout
    assert "ETA" in r.stderr  # the progress bar
    image = read_image(str(out))
    assert image.shape == (30, 40, 3) and np.all(np.isfinite(image)) and image.mean() > 0
    assert (tmp_path / "c.png").stat().st_size > 0
    umask = os.umask(0)
    os.umask(umask)
    assert out.stat().st_mode & 0o777 == 0o666 & ~umask  # an ordinary file, not mkstemp's private one
    assert not [p for p in os.listdir(tmp_path) if p.startswith(".cudapt-")]  # no temporary left


def test_render_passes_go_into_the_exr_as_layers(tmp_path):
    import OpenEXR
    out = tmp_path / "p.exr"
    r = run("render", os.path.join(SCENES, "cornell.json"), "-o", str(out), "--spp", "2", "--resolution", "24x16",
            "--device", "cpu", "--render-passes", "on", "--anti-aliasing", "off")
    assert r.returncode == 0, r.stderr
    channels = OpenEXR.File(str(out), separate_channels=True).channels()
    assert set(channels) == {"R", "G", "B", "A", "Depth.Z", "Normal.X", "Normal.Y", "Normal.Z", "Denoising Albedo.R",
                             "Denoising Albedo.G", "Denoising Albedo.B", "Denoising Normal.X", "Denoising Normal.Y",
                             "Denoising Normal.Z", "Debug Sample Count.X", "Noise.X"}
    assert np.all(channels["Debug Sample Count.X"].pixels == 1.0)  # every pixel took both samples
    noise = channels["Noise.X"].pixels  # (two samples are both outside the half buffer: no estimate yet)
    assert noise.shape == (16, 24) and np.all(noise == 0.0)
    depth = channels["Depth.Z"].pixels
    assert depth.shape == (16, 24) and np.all(np.isfinite(depth)) and 0.0 < depth.min() < 1e9
    normal = np.stack([channels[f"Normal.{c}"].pixels for c in "XYZ"], axis=-1)
    length = np.linalg.norm(normal, axis=-1)  # without jitter a pixel's samples share one point: unit or none
    assert np.all((np.abs(length - 1.0) < 1e-4) | (length == 0.0)) and np.mean(length > 0.5) > 0.5
    assert read_image(str(out)).shape == (16, 24, 3)  # Combined still reads as the image


def test_denoise_writes_the_denoised_image_and_keeps_the_noisy_one(tmp_path):
    import OpenEXR
    pytest.importorskip("pyoidn", reason="pyoidn (Intel Open Image Denoise) is not installed: pip install pyoidn")
    out, noisy = tmp_path / "d.exr", tmp_path / "n.exr"
    common = (os.path.join(SCENES, "cornell.json"), "--spp", "4", "--resolution", "32x24", "--device", "cpu")
    r = run("render", *common, "-o", str(noisy))
    assert r.returncode == 0, r.stderr
    r = run("render", *common, "--denoise", "-o", str(out))  # a bare --denoise: on
    assert r.returncode == 0, r.stderr
    channels = OpenEXR.File(str(out), separate_channels=True).channels()
    assert {"R", "G", "B", "A", "Noisy Image.R", "Noisy Image.G", "Noisy Image.B", "Noisy Image.A"} == set(channels)
    raw = read_image(str(noisy))
    kept = np.stack([channels[f"Noisy Image.{c}"].pixels for c in "RGB"], axis=-1)
    assert np.array_equal(kept, raw)
    denoised = read_image(str(out))
    # Smoother: neighbouring pixels differ far less than in the 4-spp render.
    roughness = lambda a: np.abs(np.diff(a, axis=1)).mean()
    assert roughness(denoised) < 0.5 * roughness(raw)


def test_render_passes_with_a_png_output_warn(tmp_path):
    out = tmp_path / "p.png"
    r = run("render", os.path.join(SCENES, "cornell.json"), "-o", str(out), "--spp", "1", "--resolution", "8x8",
            "--device", "cpu", "--render-passes", "on")
    assert r.returncode == 0, r.stderr
    assert "only an .exr output holds the render passes" in r.stderr and out.stat().st_size > 0


def test_info_lists_backends():
    r = run("info")
    assert r.returncode == 0 and "backends: cpu" in r.stdout


def test_bad_input_exits_non_zero_with_one_line_and_writes_nothing(tmp_path):
    bad = tmp_path / "bad.json"
    bad.write_text('{"Materials": ')
    out = tmp_path / "never.exr"
    r = run("render", str(bad), "-o", str(out))
    assert r.returncode != 0
    errors = [line for line in r.stderr.splitlines() if line.startswith("error:")]
    assert len(errors) == 1 and "not valid JSON" in errors[0]
    assert not out.exists()
    r = run("render", os.path.join(SCENES, "cornell.json"), "-o", str(out), "--spp", "0")
    assert r.returncode != 0 and "samples must be at least 1" in r.stderr and not out.exists()
    r = run("render", os.path.join(SCENES, "cornell.json"), "-o", str(tmp_path / "x.jpg"))
    assert r.returncode != 0 and "unsupported extension" in r.stderr


@pytest.mark.parametrize("sig, status", [(signal.SIGINT, 130), (signal.SIGTERM, 143)])
def test_a_stopped_render_exits_non_zero_and_writes_nothing(tmp_path, sig, status):
    # Ctrl-C, or a farm manager stopping the job: the render is cancelled, no image and no temporary
    # file is left, and the exit status says so.
    out = tmp_path / "stopped.exr"
    p = subprocess.Popen([sys.executable, "-m", "cudapt", "render", os.path.join(SCENES, "cornell.json"), "-o",
                          str(out), "--spp", "100000", "--resolution", "64x64", "--device", "cpu"],
                         stderr=subprocess.PIPE, text=True)
    assert "%" in p.stderr.read(40)  # the progress bar: rendering has begun
    p.send_signal(sig)
    _, err = p.communicate(timeout=60)
    assert p.returncode == status, err
    assert os.listdir(tmp_path) == []


def test_an_interrupted_write_keeps_the_previous_image(tmp_path, monkeypatch):
    import OpenEXR
    from cudapt import image_io
    path = tmp_path / "frame.exr"
    image_io.write_exr(str(path), np.ones((4, 4, 4), np.float32))
    before = path.read_bytes()

    class HalfWritten:
        def __init__(self, header, channels):
            pass

        def write(self, p):
            with open(p, "wb") as f:
                f.write(b"v/1\x01 half an image")
            raise KeyboardInterrupt

    monkeypatch.setattr(OpenEXR, "File", HalfWritten)
    with pytest.raises(KeyboardInterrupt):
        image_io.write_exr(str(path), np.zeros((4, 4, 4), np.float32))
    assert path.read_bytes() == before and os.listdir(tmp_path) == ["frame.exr"]


def test_command_line_overrides_the_scene_file(tmp_path):
    data = json.load(open(os.path.join(SCENES, "cornell.json")))
    data["Camera"]["RES"] = [10, 10]
    data["Camera"]["ITERATIONS"] = 1
    p = tmp_path / "s.json"
    p.write_text(json.dumps(data))
    r = run("render", str(p), "-o", str(tmp_path / "o.exr"), "--resolution", "12x8", "--device", "cpu")
    assert r.returncode == 0, r.stderr
    assert read_image(str(tmp_path / "o.exr")).shape == (8, 12, 3)
    assert "12x8, 1 spp" in r.stdout


def test_progress_piped_to_a_file_is_a_few_lines(tmp_path):
    """stderr not a terminal: a line per tenth of the render at most (here: a pipe), no carriage returns."""
    r = run("render", os.path.join(SCENES, "cornell.json"), "-o", str(tmp_path / "c.exr"), "--spp", "64",
            "--resolution", "48x48", "--device", "cpu", "--progressive", "off", "--tile-size", "8")
    assert r.returncode == 0, r.stderr
    assert "\r" not in r.stderr
    lines = [line for line in r.stderr.splitlines() if line.startswith("progress")]
    assert 1 <= len(lines) <= 12 and "100.0%" in lines[-1]


def test_progress_redraws_in_place_on_a_terminal_and_logs_by_tenths():
    from cudapt.progress import Progress

    class Stream(list):
        def __init__(self, tty):
            super().__init__()
            self.tty = tty

        def isatty(self):
            return self.tty

        def write(self, text):
            self.append(text)

        def flush(self):
            pass
    now = [0.0]
    for tty in (True, False):
        stream = Stream(tty)
        progress = Progress(stream, clock=lambda: now[0])
        for step in range(1001):  # a thousand updates over 100 s
            now[0] = step * 0.1
            progress({"progress": step / 1000})
        progress.finish()
        text = "".join(stream)
        if tty:
            assert text.count("\r") <= 100 * 4 + 1 and text.endswith("\n") and "100.0%" in text
        else:
            assert "\r" not in text and len(stream) == 11  # 0%, 10%, ..., 100%


def test_version_and_options_that_do_not_apply(tmp_path):
    import cudapt
    r = run("--version")
    assert r.returncode == 0 and r.stdout.strip() == f"cudapt {cudapt.__version__}"
    r = run("render", os.path.join(SCENES, "cornell.json"), "--frames", "1-3", "-o", str(tmp_path / "c.exr"))
    assert r.returncode == 2 and "--frames" in r.stderr and "JSON scene" in r.stderr
    assert not (tmp_path / "c.exr").exists()


def test_more_threads_than_the_system_allows_render_with_fewer(tmp_path):
    """Under an address-space limit only some of 4096 worker threads can start: the render runs on those
    that did (leaving room for the renderer's own thread), says so, and ends (it once deadlocked)."""
    import resource

    def limit():
        resource.setrlimit(resource.RLIMIT_AS, (4 << 30, 4 << 30))
    out = tmp_path / "c.exr"
    r = subprocess.run([sys.executable, "-m", "cudapt", "render", os.path.join(SCENES, "cornell.json"), "-o", str(out),
                        "--spp", "2", "--resolution", "16x16", "--device", "cpu", "--threads", "4096"],
                       capture_output=True, text=True, timeout=120, preexec_fn=limit)
    assert r.returncode == 0, r.stderr
    assert "CPU threads asked for" in r.stderr and out.exists()


def test_an_output_never_replaces_an_input(tmp_path):
    """-o naming the scene file (a JSON scene saved as .exr) or the scene's environment map: an error before
    anything is written (the .png beside an .exr output is checked the same way); inputs stay as they were."""
    import shutil
    scene = tmp_path / "scene.json"
    shutil.copy(os.path.join(SCENES, "cornell.json"), scene)
    alias = tmp_path / "scene.exr"
    shutil.copy(scene, alias)
    before = scene.read_bytes()
    r = run("render", str(alias), "-o", str(alias), "--spp", "1", "--resolution", "8x8", "--device", "cpu")
    assert r.returncode == 2 and "scene.exr, one of the scene's input files" in r.stderr, r.stderr
    assert alias.read_bytes() == before
    data = json.loads(before)
    sky = tmp_path / "sky.exr"
    from cudapt.image_io import write_exr
    write_exr(str(sky), np.ones((4, 8, 4), np.float32))
    data["EnvMap"] = {"FILE": "sky.exr"}
    (tmp_path / "lit.json").write_text(json.dumps(data))
    sky_bytes = sky.read_bytes()
    r = run("render", str(tmp_path / "lit.json"), "-o", str(sky), "--spp", "1", "--resolution", "8x8", "--device", "cpu")
    assert r.returncode == 2 and "sky.exr, one of the scene's input files" in r.stderr, r.stderr
    assert sky.read_bytes() == sky_bytes


@pytest.mark.parametrize("where", ["folder", "proc"])
def test_an_output_that_cannot_be_written_is_refused_before_rendering(tmp_path, where):
    (tmp_path / "out.exr").mkdir()
    output = str(tmp_path / "out.exr") if where == "folder" else "/proc/cudapt.exr"
    r = run("render", os.path.join(SCENES, "cornell.json"), "-o", output, "--spp", "4000", "--resolution", "64x64",
            "--device", "cpu")
    assert r.returncode == 2 and ("is a folder" in r.stderr or "cannot write in /proc" in r.stderr), r.stderr
    assert "progress" not in r.stderr  # refused before the render, not after it


def test_a_film_larger_than_memory_is_one_error(tmp_path):
    """Under a 4 GiB address-space limit a 16384x16384 film (11 GiB) cannot be held: an error, not a
    MemoryError traceback, and nothing written."""
    import resource

    def limit():
        resource.setrlimit(resource.RLIMIT_AS, (4 << 30, 4 << 30))
    out = tmp_path / "big.exr"
    r = subprocess.run([sys.executable, "-m", "cudapt", "render", os.path.join(SCENES, "cornell.json"), "-o", str(out),
                        "--spp", "1", "--resolution", "16384x16384", "--device", "cpu"],
                       capture_output=True, text=True, timeout=120, preexec_fn=limit)
    assert r.returncode == 2 and "not enough memory for a 16384x16384 film" in r.stderr, r.stderr
    assert not out.exists()


def test_frames_beyond_blenders_range_are_an_error(tmp_path):
    from cudapt.cli import _frames
    with pytest.raises(cudapt.SceneError, match="frames lie in"):
        _frames("99999999999999999999")


def test_scene_files_stay_in_their_folder(tmp_path):
    """A mesh outside the scene's folder is a warning naming where it resolves (an error with
    --strict-paths); the scene's own output name cannot point outside the working folder."""
    import shutil
    (tmp_path / "scene").mkdir()
    shutil.copy(os.path.join(SCENES, "cornell.json"), tmp_path / "scene" / "box.json")
    data = json.loads((tmp_path / "scene" / "box.json").read_text())
    (tmp_path / "tri.obj").write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
    data["Objects"].append({"TYPE": "mesh", "FILE": "../tri.obj", "MATERIAL": next(iter(data["Materials"])),
                            "TRANS": [0, 0, 0], "ROTAT": [0, 0, 0], "SCALE": [1, 1, 1]})
    data["Camera"]["FILE"] = "../../escaped"
    (tmp_path / "scene" / "box.json").write_text(json.dumps(data))
    work = tmp_path / "work"
    work.mkdir()
    args = ("render", str(tmp_path / "scene" / "box.json"), "--spp", "1", "--resolution", "8x8", "--device", "cpu")
    r = run(*args, cwd=str(work))
    assert r.returncode == 0, r.stderr
    assert "is outside the scene's folder" in r.stderr and str(tmp_path / "tri.obj") in r.stderr
    assert (work / "escaped.exr").exists() and not (tmp_path.parent / "escaped.exr").exists()
    r = run(*args, "--strict-paths", cwd=str(work))
    assert r.returncode == 2 and "refused (--strict-paths)" in r.stderr


def test_a_killed_writers_temporary_file_is_cleaned_on_the_next_write(tmp_path):
    dead = subprocess.run([sys.executable, "-c", "import os; print(os.getpid())"], capture_output=True,
                          text=True).stdout.strip()
    orphan = tmp_path / f".cudapt-{dead}-abc.exr"
    orphan.write_bytes(b"")
    r = run("render", os.path.join(SCENES, "cornell.json"), "-o", str(tmp_path / "c.exr"), "--spp", "1",
            "--resolution", "8x8", "--device", "cpu")
    assert r.returncode == 0, r.stderr
    assert not orphan.exists()
