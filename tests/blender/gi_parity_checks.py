"""Block comparison with a statistical tolerance, for renders that are still noisy (pure numpy).

Each engine renders a case twice with independent seeds, a and b, at half the samples each. The
image is (a + b) / 2; for a block of n pixels the variance of its mean is estimated from the
difference, in which the scene's own structure cancels: var = mean_block((a - b)^2) / (4 n).

A block (per channel) then counts as off by its *excess*: the part of |Morpho - Cycles| beyond
`sigmas` standard deviations of the noise of both, relative to Cycles' block mean (or, for a
block darker than DARK_FRACTION of the brightest, to the brightest block). The issue's floor is
on the 90th percentile over blocks ("per-block means within 2 % (p90)"): the p90 of the excess
must stay within the tolerance. With no noise this is exactly the floor; with noise it is the
floor widened by `sigmas` times the measured noise, which the report states beside it.
"""
from dataclasses import dataclass, field

import numpy as np

from parity_checks import DARK_FRACTION, block_means, image_blocks


def block_noise(a, b, blocks):
    """Standard deviation of each block mean of (a + b) / 2: (rows, cols, 3)."""
    difference = np.asarray(a, np.float64)[..., :3] - np.asarray(b, np.float64)[..., :3]
    sigma = np.empty((*blocks, 3))
    for i, j, block in image_blocks(difference, blocks):
        sigma[i, j] = np.sqrt((block ** 2).mean(axis=0) / (4.0 * len(block)))
    return sigma


@dataclass
class NoisyBlockReport:
    p90_error: float = 0.0        # p90 over blocks of |Morpho - Cycles| / reference
    p90_excess: float = 0.0       # p90 of the error beyond `sigmas` noise standard deviations
    max_excess: float = 0.0
    p90_noise: float = 0.0        # p90 of sigma / reference (both engines together)
    mean_ratio: float = 1.0       # Morpho / Cycles over the lit blocks, all channels
    compared: int = 0             # lit blocks x channels
    worst: list = field(default_factory=list)   # (row, col, channel, Cycles, Morpho, sigma)


def compare_noisy_blocks(cycles_pair, morpho_pair, blocks, sigmas=2.0):
    """cycles_pair, morpho_pair: (seed-0 image, seed-1 image) of each engine."""
    cycles = 0.5 * (np.asarray(cycles_pair[0], np.float64) + cycles_pair[1])
    morpho = 0.5 * (np.asarray(morpho_pair[0], np.float64) + morpho_pair[1])
    ref, got = block_means(cycles, blocks), block_means(morpho, blocks)
    sigma = np.hypot(block_noise(*cycles_pair, blocks), block_noise(*morpho_pair, blocks))
    brightest = ref.max()
    lit = ref > DARK_FRACTION * brightest
    scale = np.where(lit, ref, brightest)
    error = np.abs(got - ref) / scale
    excess = np.maximum(np.abs(got - ref) - sigmas * sigma, 0.0) / scale
    report = NoisyBlockReport(
        p90_error=float(np.percentile(error, 90)), p90_excess=float(np.percentile(excess, 90)),
        max_excess=float(excess.max()), p90_noise=float(np.percentile(sigma / scale, 90)),
        mean_ratio=float(got[lit].sum() / ref[lit].sum()), compared=int(lit.sum()))
    order = np.argsort(excess, axis=None)[::-1][:6]
    for flat in order:
        i, j, c = np.unravel_index(flat, excess.shape)
        report.worst.append((int(i), int(j), int(c), round(float(ref[i, j, c]), 5), round(float(got[i, j, c]), 5),
                             round(float(sigma[i, j, c]), 5)))
    return report
