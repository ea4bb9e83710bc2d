"""The error measure the benchmarks share: relMSE = mean((x - r)^2 / (r^2 + 0.01)) against a reference
image r, and one render's variance in the same measure from two renders with different seeds (half their
mean squared difference), which needs no converged reference: both are unbiased estimates of one image."""
import numpy as np


def rel_mse(image, reference) -> float:
    return float(np.mean((image - reference) ** 2 / (reference ** 2 + 0.01)))


def seed_pair_rel_mse(a, b, reference) -> float:
    return float(np.mean(0.5 * (a - b) ** 2 / (reference ** 2 + 0.01)))
