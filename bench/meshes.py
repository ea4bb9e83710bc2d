"""The two procedural meshes of the traversal benchmarks (issue: Aila & Laine style), made with numpy."""
import numpy as np


def heightfield(n_side: int = 1000):
    """A 1000 x 1000 vertex heightfield, about 2M triangles: z = 0.08 sin(23x) cos(19y) + 0.02 noise."""
    rng = np.random.default_rng(0)
    x, y = np.meshgrid(np.linspace(-1, 1, n_side), np.linspace(-1, 1, n_side))
    z = 0.08 * np.sin(23 * x) * np.cos(19 * y) + 0.02 * rng.standard_normal(x.shape)
    positions = np.stack([x, y, z], -1).reshape(-1, 3).astype(np.float32)
    i = np.arange(n_side * n_side).reshape(n_side, n_side)[:-1, :-1].ravel()
    indices = np.concatenate([np.stack([i, i + 1, i + n_side], 1), np.stack([i + 1, i + n_side + 1, i + n_side], 1)])
    return positions, indices.astype(np.int32)


def soup(n: int = 1_000_000):
    """1M triangles with random centres in [-1, 1]^3 and vertices jittered by N(0, 0.03^2)."""
    rng = np.random.default_rng(1)
    centres = rng.uniform(-1, 1, (n, 1, 3))
    positions = (centres + rng.normal(0, 0.03, (n, 3, 3))).reshape(-1, 3).astype(np.float32)
    return positions, np.arange(3 * n, dtype=np.int32).reshape(-1, 3)
