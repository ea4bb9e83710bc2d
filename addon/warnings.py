"""The warning category for scene problems cudapt can render around (a missing file it found elsewhere,
an unknown key, dropped triangles)."""
import warnings as _warnings


class SceneWarning(UserWarning):
    """Something in the scene was approximated or skipped; the message names the object."""


def warn(message: str) -> None:
    _warnings.warn(message, SceneWarning, stacklevel=3)
