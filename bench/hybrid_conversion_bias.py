"""How the path integrator's RGB -> spectrum conversion at spectral elements biases the image
(docs/ARCHITECTURE.md, "The hybrid colour along paths"). Never a CI test.

    PYTHONPATH=build/python /usr/bin/python3 bench/hybrid_conversion_bias.py [--samples 256]

1. Furnace (tests/python/test_hybrid_paths.py): the render against the recursive definition with
   the same conversion U, for U = the smooth basis, the upsampled primaries (both linear: the
   render converges to its definition) and Jakob-Hanika per conversion (not additive: converting
   one-sample estimates converges elsewhere; its definition is solved by fixed-point iteration).
2. Film sphere by a red wall: bias against full spectral (16 bins) of each conversion, from
   pairs of renders per configuration (variance measured, not guessed), on 4 x 4 pixel blocks.
"""
import argparse
import pathlib
import sys

import numpy as np

ROOT = pathlib.Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests" / "python"))

import morpho_core  # noqa: E402
from test_hybrid_paths import (BINS, FURNACE, LAM, LINEAR_SRGB_FROM_XYZ, block_means,  # noqa: E402
                               film_and_wall_scene, furnace_render, smooth_basis_bins)

METHODS = ("smooth", "primaries", "jakob_hanika")


def bins(dense):
    return morpho_core.sampled_from_spectrum(LAM, dense, 380.0, 780.0, BINS, "box")


def upsampled_illuminant(rgb):
    return bins(morpho_core.spectrum_from_linear_srgb(np.maximum(rgb, 0.0), LAM, "jakob_hanika", "illuminant"))


def furnace_definition(method, c, f_desc, emission):
    """Fixed point of r = c (E + r + M s), s = f (S_E + U(r) + s), by iteration."""
    c, emission = np.asarray(c, float), np.asarray(emission, float)
    f = morpho_core.spectrum_values(f_desc, morpho_core.spectral_grid_centers(380.0, 780.0, BINS))
    m = LINEAR_SRGB_FROM_XYZ @ morpho_core.xyz_weights(380.0, 780.0, BINS)
    if method == "smooth":
        basis = smooth_basis_bins()
        convert = lambda rgb: basis @ rgb  # noqa: E731
    elif method == "primaries":
        basis = np.stack([upsampled_illuminant(np.eye(3)[k]) for k in range(3)], 1)
        convert = lambda rgb: basis @ rgb  # noqa: E731
    else:
        convert = upsampled_illuminant
    s_e = upsampled_illuminant(emission)
    r, s = np.zeros(3), np.zeros(BINS)
    for _ in range(400):
        r = c * (emission + r + m @ s)
        s = f * (s_e + convert(r) + s)
    return emission + r + m @ s


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--samples", type=int, default=256)
    parser.add_argument("--furnace-samples", type=int, default=512)
    args = parser.parse_args()

    print("1. furnace: render vs its own recursive definition (relative error per channel)")
    for method in METHODS:
        got = furnace_render(**FURNACE, settings={"mode": "hybrid", "samples": args.furnace_samples, "rgb_to_spectrum": method})
        want = furnace_definition(method, **FURNACE)
        print(f"   {method:<13} render {np.round(got, 5)}  definition {np.round(want, 5)}  "
              f"error {np.round((got - want) / want, 4)}")

    print(f"2. film sphere by a red wall, {args.samples} spp, bias against full spectral on 4x4 blocks")

    def render(mode, seed, method="smooth"):
        settings = {"max_bounces": 8, "spectral": {"samples": BINS}, "mode": mode, "samples": args.samples,
                    "seed": seed, "rgb_to_spectrum": method}
        return block_means(film_and_wall_scene().render(settings)["combined"])

    reference, reference_2 = render("spectral", 1), render("spectral", 2)
    var_reference = np.mean((reference - reference_2) ** 2) / 2
    scale = float(np.sqrt(np.mean(reference ** 2)))
    for method in METHODS + ("rgb mode",):
        if method == "rgb mode":
            a, b = render("rgb", 3), render("rgb", 4)
        else:
            a, b = render("hybrid", 3, method), render("hybrid", 4, method)
        var = np.mean((a - b) ** 2) / 2
        bias = np.sqrt(max(np.mean((a - reference) ** 2) - var - var_reference, 0.0))
        print(f"   {method:<13} bias {bias:.5f} = {bias / scale:.3%} of the image rms (noise rms {np.sqrt(var):.5f})")


if __name__ == "__main__":
    main()
