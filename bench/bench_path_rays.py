"""Path rays against bare Embree on the same rays (issue 10: path rays >= 60 % of the bare
Embree rate). Never a CI test.

    PYTHONPATH=build/python /usr/bin/python3 bench/bench_path_rays.py [--size 160] [--samples 8] [--repeats 3]

For each scene the path integrator renders (all shading, sampling and spectral work included),
then every ray it traced (camera, bounce and shadow rays, recorded from the same samples) is
replayed through bare rtcIntersect1 / rtcOccluded1 in the same thread arena. Prints both rates
and their ratio; the machine is shared, so read ratios, not absolute rates.
"""
import argparse
import pathlib
import statistics
import sys

ROOT = pathlib.Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests" / "python"))

from render_scenes import box_room, gold_bug_scene  # noqa: E402

SCENES = {
    "box room (rgb)": lambda size: box_room(size),
    "gold bug (hybrid film)": lambda size: gold_bug_scene(size, size),
}


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--size", type=int, default=160)
    parser.add_argument("--samples", type=int, default=8)
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--runs", type=int, default=3, help="benchmark runs per scene (median ratio)")
    parser.add_argument("--threads", type=int, default=0)
    args = parser.parse_args()
    print(f"{'scene':<24} {'rays':>10} {'bounce':>9} {'shadow':>9} {'path Mrays/s':>13} {'bare Mrays/s':>13} {'ratio':>6}")
    for name, build in SCENES.items():
        rows = []
        for _ in range(args.runs):
            b = build(args.size).benchmark_path_rays({"samples": args.samples, "threads": args.threads}, args.repeats)
            rows.append(b)
        ratio = statistics.median(r["path_mrays_per_s"] / r["bare_embree_mrays_per_s"] for r in rows)
        b = rows[-1]
        print(f"{name:<24} {b['rays']:>10} {b['bounce_rays']:>9} {b['shadow_rays']:>9} "
              f"{statistics.median(r['path_mrays_per_s'] for r in rows):>13.2f} "
              f"{statistics.median(r['bare_embree_mrays_per_s'] for r in rows):>13.2f} {ratio:>6.2f}")


if __name__ == "__main__":
    main()
