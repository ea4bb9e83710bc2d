"""Variants of one scene timed side by side: each rendered `repeat` times, interleaved so that drift on the
machine hits every variant alike, keeping each one's best time (bench/program_cost.py, alpha_cards.py)."""
from cudapt import native
from cudapt.scene import SceneDescription


def time_interleaved(scenes: dict, repeat: int, **settings) -> tuple[dict, dict, str]:
    """scenes: name -> built scene. Returns each name's best seconds, its last image and the device."""
    best = {name: float("inf") for name in scenes}
    images, device = {}, ""
    rs = native.settings_for(SceneDescription(), **settings)
    for _ in range(repeat):
        for name, scene in scenes.items():
            images[name], stats = native.render(scene, rs)
            best[name] = min(best[name], stats["elapsed"])
            device = stats["device"]
    return best, images, device
