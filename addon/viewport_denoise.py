"""Cycles' viewport denoising for the viewport session: the full-resolution preview is denoised once it has
Start Sample samples, on a worker thread (Open Image Denoise releases the GIL; one 960x540 picture takes
0.8 s on two cores), so that Blender's thread never waits for it. The newest picture is denoised once the
one before is done; pictures that arrive meanwhile are dropped, and a restart drops what was in flight."""
from __future__ import annotations

from concurrent.futures import Future, ThreadPoolExecutor

import numpy as np

from . import denoise
from .warnings import warn


class ViewportDenoiser:
    def __init__(self, values: dict):
        self.values = values
        self._executor: ThreadPoolExecutor | None = None
        self._job: Future | None = None
        self._job_generation = 0
        self._waiting: tuple | None = None  # the newest picture not yet handed to the worker
        self._generation = 0  # counts restarts: results of an older one are dropped

    @property
    def enabled(self) -> bool:
        return bool(self.values.get("viewport_denoise"))

    @property
    def guided(self) -> bool:
        """Whether the denoiser wants the albedo (and normal) passes recorded."""
        return self.enabled and self.values.get("viewport_denoise_input", "rgb_albedo") != "rgb"

    def wants(self, samples: int) -> bool:
        return self.enabled and samples >= self.values.get("viewport_denoise_start_sample", 1)

    @property
    def busy(self) -> bool:
        """A picture is being denoised or waits to be."""
        return self._job is not None or self._waiting is not None

    def submit(self, rgba: np.ndarray, passes: dict, samples: int) -> None:
        self._waiting = (rgba, passes, samples)
        if self._job is None:
            self._start_waiting()

    def take(self) -> tuple[np.ndarray, int] | None:
        """The newest denoised picture of the current render and its samples, once one is done (None
        before, or where the denoiser is unavailable: denoise.denoise has warned)."""
        if self._job is None or not self._job.done():
            return None
        job, generation = self._job, self._job_generation
        self._job = None
        if self._waiting is not None:
            self._start_waiting()
        image, samples = job.result()
        if generation != self._generation or image is None:
            return None
        return image, samples

    def reset(self) -> None:
        """The render restarted: what is waiting or in flight belongs to the old picture."""
        self._generation += 1
        self._waiting = None

    def close(self) -> None:
        self.reset()
        if self._executor is not None:
            self._executor.shutdown(wait=False, cancel_futures=True)
            self._executor = None

    def _start_waiting(self) -> None:
        rgba, passes, samples = self._waiting
        self._waiting = None
        if self._executor is None:
            self._executor = ThreadPoolExecutor(max_workers=1, thread_name_prefix="cudapt-viewport-denoise")
        self._job_generation = self._generation
        self._job = self._executor.submit(self._denoise, rgba, passes, samples)

    def _denoise(self, rgba: np.ndarray, passes: dict, samples: int) -> tuple[np.ndarray | None, int]:
        """On the worker: the denoised picture, or None (with a warning) where the denoiser failed."""
        v = self.values
        try:
            return denoise.denoise(rgba, passes, v.get("viewport_denoise_prefilter", "fast"),
                                   v.get("viewport_denoise_quality", "balanced"),
                                   v.get("viewport_denoise_input", "rgb_albedo")), samples
        except Exception as e:  # the library's own error: the preview stays as rendered, Blender keeps drawing
            warn(f"viewport denoise: Intel Open Image Denoise failed ({e}); the preview is left undenoised")
            return None, samples
