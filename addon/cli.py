"""python -m cudapt: render JSON scene files, list devices."""
from __future__ import annotations

import argparse
import os
import signal
import sys
import tempfile
import warnings

from . import __version__, _core
from .progress import Progress
from .settings import SETTINGS


def _bool(text: str) -> bool:
    t = text.lower()
    if t in ("1", "on", "true", "yes"):
        return True
    if t in ("0", "off", "false", "no"):
        return False
    raise argparse.ArgumentTypeError(f"expected on/off, got '{text}'")


def _resolution(text: str) -> tuple[int, int]:
    try:
        w, h = (int(v) for v in text.lower().split("x"))
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected WIDTHxHEIGHT, got '{text}'") from None
    return w, h


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="python -m cudapt", description="cudapt path tracer")
    p.add_argument("--version", action="version", version=f"cudapt {__version__}")
    sub = p.add_subparsers(dest="command", required=True)
    r = sub.add_parser("render", help="render a scene file")
    r.add_argument("scene", help="scene .json (the seed's format or cudapt's), or a .blend (needs bpy)")
    r.add_argument("--frames", help="frames of a .blend to render, A-B or A; '#' in -o is the frame number")
    r.add_argument("-o", "--output", help="output image (.exr linear; a .png sRGB preview is written beside)")
    r.add_argument("--spp", type=int, dest="samples", help="samples per pixel (alias of --samples)")
    r.add_argument("--depth", type=int, dest="max_depth", help="max path segments (alias of --max-depth)")
    r.add_argument("--resolution", type=_resolution, help="WIDTHxHEIGHT")
    r.add_argument("--quiet", action="store_true", help="no progress bar")
    r.add_argument("--strict-paths", action="store_true",
                   help="a JSON scene may read no file outside its own folder (otherwise a warning)")
    for s in SETTINGS:
        kwargs = {"dest": s.name, "help": s.help, "default": None}
        if s.kind is bool:
            kwargs.update(type=_bool, metavar="on|off", nargs="?", const=True)  # a bare --denoise: on
        elif isinstance(s.kind, tuple):
            kwargs.update(choices=s.kind)
        else:
            kwargs.update(type=s.kind)
        r.add_argument(s.flag, **kwargs)
    sub.add_parser("info", help="backends compiled in and devices found")
    return p


def _overrides(args) -> dict:
    overrides = {s.name: getattr(args, s.name) for s in SETTINGS}
    if args.resolution:
        overrides["width"], overrides["height"] = args.resolution
    return overrides


MAX_FRAME = 1048574  # Blender's MAXFRAME


def _frames(text: str) -> range:
    try:
        a, _, b = text.partition("-")
        start, end = int(a), int(b or a)
    except ValueError:
        raise _core.SceneError(f"--frames: expected A-B or A, got '{text}'") from None
    if end < start:
        raise _core.SceneError(f"--frames: end {end} is before start {start}")
    if not -MAX_FRAME <= start <= end <= MAX_FRAME:
        raise _core.SceneError(f"--frames: Blender's frames lie in -{MAX_FRAME}..{MAX_FRAME}, got '{text}'")
    return range(start, end + 1)


def _render_blend(args) -> int:
    from . import native
    from .settings import make_settings
    try:
        from .blender import headless
    except ImportError as e:
        raise _core.SceneError(f"{args.scene}: rendering a .blend needs Blender's bpy module ({e})") from None
    if not os.path.isfile(args.scene):
        raise _core.SceneError(f"{args.scene}: file not found")
    scene = headless.open_blend(args.scene)
    frames = _frames(args.frames) if args.frames else range(scene.frame_current, scene.frame_current + 1)
    pattern = args.output or os.path.splitext(os.path.abspath(args.scene))[0] + "_####.exr"
    if len(frames) > 1 and "#" not in pattern:
        raise _core.SceneError(f"output {pattern}: several frames need '#' in the name for the frame number")
    for frame in frames:
        prepared = headless.export_frame(scene, frame)
        for m in prepared.warnings:
            sys.stderr.write(f"warning: {m}\n")
        pass_names = [p[0] for p in prepared.passes]
        values = dict(prepared.values)
        values.update({k: v for k, v in _overrides(args).items() if v is not None})
        settings = make_settings(values)
        output = headless.frame_path(pattern, frame)
        _check_output(output, headless.input_files(args.scene))
        _render_one(args, native.build(prepared.description), settings, output, pass_names or None,
                    lambda path, image: headless.write_preview(scene, path, image))
    return 0


def _default_output(desc) -> str:
    """Without -o: the scene's FILE name (the seed's Camera FILE) in the working folder, never elsewhere."""
    name = str(desc.settings.get("output", "render"))
    base = os.path.basename(name.replace("\\", "/")) or "render"
    if base != name:
        sys.stderr.write(f"warning: the scene's output name '{name}' is written as '{base}' in the working folder\n")
    return os.path.join(os.getcwd(), base + ".exr")


def _check_output(output: str, inputs=()) -> None:
    """Refuses an output that cannot be written, or that would replace one of the scene's input files (the
    output or the .png preview an .exr gets beside it), before anything is built or rendered."""
    ext = os.path.splitext(output)[1].lower()
    if ext not in (".exr", ".png"):
        raise _core.SceneError(f"output {output}: unsupported extension '{ext}' (use .exr or .png)")
    folder = os.path.dirname(os.path.abspath(output))
    if not os.path.isdir(folder):
        raise _core.SceneError(f"output {output}: folder does not exist")
    if os.path.isdir(output):
        raise _core.SceneError(f"output {output}: is a folder")
    try:  # the one sure test of a folder's writability (permissions, read-only mounts, /proc): write there
        with tempfile.NamedTemporaryFile(dir=folder, prefix=".cudapt-check-"):
            pass
    except OSError as e:
        raise _core.SceneError(f"output {output}: cannot write in {folder} ({e.strerror})") from None
    written = [output] + ([os.path.splitext(output)[0] + ".png"] if ext == ".exr" else [])
    real_inputs = {os.path.realpath(p) for p in inputs}
    for path in written:
        if os.path.realpath(path) in real_inputs:
            raise _core.SceneError(f"output {output}: would overwrite {path}, one of the scene's input files")


def _render_one(args, native_scene, settings, output, pass_names=None, write_preview=None) -> None:
    """Renders and writes output; with render passes, an .exr gets them as layers (pass_names: which;
    None: all). An .exr gets a .png preview beside it, by write_preview(path, image) (a .blend's colour
    management) or else in sRGB."""
    from . import image_io, native
    progress = Progress(sys.stderr, args.quiet)
    try:
        image, stats = native.render(native_scene, settings, progress)
    finally:
        progress.finish()
    if stats["message"]:
        sys.stderr.write(stats["message"] + "\n")
    passes = {n: a for n, a in stats.get("passes", {}).items() if pass_names is None or n in pass_names}
    image_io.write_image(output, image, passes, write_preview)
    written = [output]
    if output.lower().endswith(".exr"):
        written.append(os.path.splitext(output)[0] + ".png")
        (write_preview or image_io.write_png)(written[-1], image)
    rate = stats["samples_per_second"] / 1e6
    print(f"{settings.width}x{settings.height}, {native.samples_text(stats, settings, 'spp')}, depth {settings.max_depth} on "
          f"{stats['device']}: {stats['elapsed']:.2f} s, {rate:.2f} Msamples/s, "
          f"{stats['segments_per_second'] / 1e6:.2f} Msegments/s, {stats['dropped_samples']} dropped samples, "
          f"estimated relMSE {stats['error_estimate']:.2g}")
    print("wrote " + ", ".join(written))


def _command_line_settings(native, desc, overrides: dict, args):
    """The scene's settings with the command line's on top. The file's own were checked as it loaded, so
    an error here is an option's: it is named with the value given."""
    try:
        settings = native.settings_for(desc, **overrides)
        if overrides.get("max_depth") == 0:
            raise _core.SceneError("settings: max_depth 0 traces no path segment (the image would be black)")
        return settings
    except _core.SceneError as e:
        message = str(e)
        for s in SETTINGS:
            value = overrides.get(s.name)
            if value is not None and f"settings: {s.name} " in message:
                given = f"--resolution {args.resolution[0]}x{args.resolution[1]}" if (
                    s.name in ("width", "height") and args.resolution) else f"{s.flag} {value}"
                raise _core.SceneError(f"{given}: {message}") from None
        raise _core.SceneError(f"the command line's settings: {message}") from None


def _render(args) -> int:
    from . import native, scene_json
    from .warnings import SceneWarning

    def show(message, category, filename, lineno, file=None, line=None):
        sys.stderr.write(f"warning: {message}\n")
    warnings.showwarning = show
    warnings.simplefilter("always", SceneWarning)

    if args.scene.lower().endswith(".blend"):
        return _render_blend(args)
    if args.frames:
        raise _core.SceneError(f"--frames: {args.scene} is a JSON scene, which has one frame (--frames is for .blend files)")
    desc = scene_json.load(args.scene, strict_paths=args.strict_paths)
    overrides = _overrides(args)
    if overrides.get("device") is None:
        overrides["device"] = "auto"
    settings = _command_line_settings(native, desc, overrides, args)
    output = args.output or _default_output(desc)
    _check_output(output, desc.inputs)
    try:
        native_scene = native.build(desc)
    except _core.SceneError as e:  # what the core refuses in the file's values: named with the file
        raise scene_json.naming(args.scene, e) from None
    _render_one(args, native_scene, settings, output)
    return 0


def _info() -> int:
    print(f"cudapt {__import__('cudapt').__version__}")
    print("backends: cpu" + (", cuda" if _core.cuda_compiled() else " (built without CUDA)"))
    ok, why = _core.cuda_status()
    if not _core.cuda_compiled():
        return 0
    if not ok:
        print(f"cuda: no usable device ({why})")
    for d in _core.cuda_devices():
        print(f"cuda:{d['index']}: {d['name']} (sm_{d['compute_capability'].replace('.', '')}, "
              f"{d['total_memory'] / 2**30:.1f} GiB, {d['free_memory'] / 2**30:.1f} GiB free, "
              f"{d['multiprocessors']} SMs)")
    return 0


class _Terminated(Exception):
    """SIGTERM (how farm managers stop a job), raised in the main thread so the render is cancelled and
    an image being written is abandoned the same way as on Ctrl-C."""


def _raise_terminated(signum, frame):
    raise _Terminated()


def main(argv=None) -> int:
    args = _parser().parse_args(argv)
    if argv is None:  # the process is ours (python -m cudapt), not a caller's
        signal.signal(signal.SIGTERM, _raise_terminated)
    try:
        if args.command == "info":
            return _info()
        code = _render(args)
        if "bpy" in sys.modules and argv is None:
            # The bpy module of Blender 4.2 can crash in its own teardown at interpreter exit, after all
            # frames are written: leave without it so a farm sees the real exit status.
            sys.stdout.flush()
            sys.stderr.flush()
            os._exit(code)
        return code
    except _core.Error as e:
        sys.stderr.write(f"\nerror: {e}\n")
        return 2
    except KeyboardInterrupt:
        sys.stderr.write("\ninterrupted\n")
        return 130
    except _Terminated:
        sys.stderr.write("\nterminated\n")
        return 143


if __name__ == "__main__":
    sys.exit(main())
