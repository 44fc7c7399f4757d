"""Image noise from two renders that differ only in their seed, and the samples a renderer needs
to match another's noise (used to pick Cycles' samples for Table 1)."""
import math

import numpy as np


def relative_noise(image_a, image_b):
    """Relative RMS noise of one render: for independent renders a and b of the same expected
    image, Var(a - b) = 2 Var(a), so sigma = rms(a - b) / sqrt(2), divided by the mean value so
    that renderers with slightly different brightness compare. RGB channels only."""
    a = np.asarray(image_a, np.float64)[..., :3]
    b = np.asarray(image_b, np.float64)[..., :3]
    if a.shape != b.shape:
        raise ValueError(f"images differ in shape: {a.shape} vs {b.shape}")
    mean = float(0.5 * (a + b).mean())
    if not mean > 0.0:
        raise ValueError("the images are black: no noise level to measure")
    return float(np.sqrt(np.mean((a - b) ** 2) / 2.0)) / mean


def samples_for_noise(samples, noise, target_noise):
    """Samples at which a Monte Carlo render with `noise` at `samples` reaches `target_noise`
    (noise ~ 1 / sqrt(samples)), rounded up, at least 1."""
    if not (noise > 0.0 and target_noise > 0.0):
        raise ValueError("noise levels must be positive")
    return max(1, math.ceil(samples * (noise / target_noise) ** 2 - 1e-9))
