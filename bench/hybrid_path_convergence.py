"""Hybrid with GI against full spectral at 1 nm as the samples grow (issue 10's accuracy floor;
never a CI test). At the figures' own 16 spp the path integrator's hybrid error on the spectral
pixels is mostly noise: hybrid and spectral paths share the seed but not every random decision
(Russian roulette follows each mode's own estimate of the throughput), so their noise does not cancel
as the Whitted tracer's does. This measures the same pair at more samples.

    /usr/bin/python3 bench/accuracy.py --integrators path     # writes the dumps in build/bench/dumps
    /usr/bin/python3 bench/hybrid_path_convergence.py fig2b 16 64 [--scale 0.5]

Prints, per sample count, mean (p95) CIEDE2000 of hybrid (16 sampled bins, the scenes' setting)
against spectral mode at 401 bins, seed 0 for both, over all pixels and over the spectral pixels
(the hybrid render's spectral_mask), as bench/accuracy.py measures them.
"""
import argparse
import pathlib
import sys

ROOT = pathlib.Path(__file__).resolve().parents[1]
sys.path[:0] = [str(ROOT / "bench"), str(ROOT / "build" / "python")]
import morpho_core  # noqa: E402
import bench_harness as harness  # noqa: E402
import scene_io  # noqa: E402
from accuracy import REFERENCE_SPECTRAL  # noqa: E402
from metrics import image_delta_e  # noqa: E402

HYBRID_SPECTRAL = {"representation": "sampled", "samples": 16}


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("scene", help="a dump in build/bench/dumps (fig1, fig2a, fig2b)")
    parser.add_argument("samples", type=int, nargs="+")
    parser.add_argument("--scale", type=float, default=0.5, help="resolution scale (bench/accuracy.py's --path-scale)")
    args = parser.parse_args()
    data = scene_io.load_scene_data(harness.BUILD_DIR / "bench" / "dumps" / f"{args.scene}.npz")[0]
    w, h = scene_io.resolution(data)
    data = scene_io.with_resolution(data, max(1, round(w * args.scale)), max(1, round(h * args.scale)))

    def render(mode, spectral, spp, **extra):
        settings = harness.core_settings(data, mode, spectral, seed=0, samples=spp, integrator="path", **extra)
        return harness.time_core_render(morpho_core, data, settings)[1]

    mask = render("hybrid", HYBRID_SPECTRAL, 4, hybrid_passes=True)["spectral_mask"] > 0.5
    for spp in args.samples:
        reference = render("spectral", REFERENCE_SPECTRAL, spp)["combined"]
        hybrid = render("hybrid", HYBRID_SPECTRAL, spp)["combined"]
        every, spectral = image_delta_e(hybrid, reference), image_delta_e(hybrid, reference, mask=mask)
        print(f"{args.scene} {scene_io.resolution(data)[0]}x{scene_io.resolution(data)[1]}, {spp} spp: hybrid sampled 16 "
              f"vs spectral 401 bins: all pixels {every['mean']:.3f} (p95 {every['p95']:.3f}), spectral pixels "
              f"{spectral['mean']:.3f} (p95 {spectral['p95']:.3f})", flush=True)


if __name__ == "__main__":
    main()
