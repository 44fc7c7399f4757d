"""Why hybrid differs from full spectral on the spectral pixels even at 401 bins: the same scene
three ways, hybrid 401 bins against spectral 401 bins (same samples and seed), CIEDE2000 on the
insect's pixels (the as-exported hybrid render's spectral_mask > 0.5) and on all pixels.

    /usr/bin/python3 bench/hybrid_gap.py build/bench/dumps/fig1.npz [--scale 0.5] [--samples 8]

  as exported   - an RGB world; in hybrid the sky seen in the film arrives as RGB and becomes
                  r Br + g Bg + b Bb (the upsampled primaries), in spectral mode the world is
                  one upsampled spectrum;
  world SPD     - the world given, as its own spectrum, the very spectrum spectral mode
                  upsamples from its RGB (Jakob-Hanika, illuminant), luminance kept: both modes
                  now see the same sky spectrum in the film;
  black world   - no sky light at all (both modes).
A gap that closes with "world SPD" comes from how the RGB light reaching the film is turned
into a spectrum, not from the spectral representation.
"""
import argparse
import copy
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import bench_harness as harness  # noqa: E402
import scene_io  # noqa: E402
from metrics import image_delta_e  # noqa: E402

LUMINANCE_FROM_LINEAR_SRGB = np.array([0.2126729, 0.7151522, 0.0721750])
FULL = {"representation": "sampled", "samples": 401}


def with_world_spectrum(data):
    """`data` whose world carries the spectrum spectral mode would upsample from its RGB. A
    world spectrum is normalised to luminance 1 (docs/ARCHITECTURE.md): strength takes Y."""
    world = dict(data.world)
    rgb = np.asarray(world["color"], float)
    changed = copy.copy(data)
    changed.world = {"color": list(rgb), "strength": float(world.get("strength", 1.0) * rgb @ LUMINANCE_FROM_LINEAR_SRGB),
                     "spectrum": {"kind": "rgb", "rgb": list(rgb), "method": data.settings.get("upsampling", "jakob_hanika"),
                                  "type": "illuminant"}}
    return changed


def with_black_world(data):
    changed = copy.copy(data)
    changed.world = {"color": [0.0, 0.0, 0.0], "strength": 0.0}
    return changed


def gap(core, data, samples, mask=None):
    """(dE all pixels, dE on `mask` or the hybrid render's spectral pixels, the mask used)."""
    def render(mode):
        settings = harness.core_settings(data, mode, FULL, samples=samples, seed=0, hybrid_passes=True)
        return harness.time_core_render(core, data, settings)[1]
    reference, hybrid = render("spectral"), render("hybrid")
    if mask is None:
        mask = hybrid["spectral_mask"] > 0.5
    return image_delta_e(hybrid["combined"], reference["combined"]), \
        image_delta_e(hybrid["combined"], reference["combined"], mask=mask), mask


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("dump")
    parser.add_argument("--scale", type=float, default=0.5)
    parser.add_argument("--samples", type=int, default=8)
    args = parser.parse_args()
    sys.path.insert(0, str(harness.BUILD_DIR / "python"))
    import morpho_core
    data, _ = scene_io.load_scene_data(args.dump)
    w, h = scene_io.resolution(data)
    data = scene_io.with_resolution(data, max(1, round(w * args.scale)), max(1, round(h * args.scale)))
    print(f"{args.dump} at {scene_io.resolution(data)}, {args.samples} spp, hybrid 401 bins vs spectral 401 bins")
    print(f"{'scene variant':<14} {'dE all: mean':>12} {'p95':>7} {'insect px: mean':>16} {'p95':>7} {'max':>7}")
    mask = None
    for name, variant in (("as exported", data), ("world SPD", with_world_spectrum(data)),
                          ("black world", with_black_world(data))):
        everything, insect, used = gap(morpho_core, variant, args.samples, mask)
        mask = used if mask is None else mask
        print(f"{name:<14} {everything['mean']:12.3f} {everything['p95']:7.3f} {insect['mean']:16.3f} "
              f"{insect['p95']:7.3f} {insect['max']:7.3f}")


if __name__ == "__main__":
    main()
