"""What Blender's passes cost (never a CI test): the same render with no pass, with every data and
Cryptomatte pass (Depth, Mist, Position, Normal, Vector, UV, IndexOB, IndexMA, CryptoObject,
CryptoMaterial, CryptoAsset at 6 levels) plus the hybrid passes, with every light pass (DiffDir ...
Env, AO) on top, and with the complete spectral EXR on top of all, interleaved run by run on one scene object (the BVH is built once, before timing).

    PYTHONPATH=build/python /usr/bin/python3 bench/passes_overhead.py [--size 384] [--samples 16] [--runs 5] [--threads 1]

Times are the process's CPU time around Scene.render (tiles, film resolve, pass resolve, the EXR
write; CPU time, not wall clock, so other users of a shared machine count less), reported as the
ratio of medians and the ratio of minima (load only ever adds time) measured in the same run.
"""
import argparse
import pathlib
import statistics
import sys
import tempfile
import time

ROOT = pathlib.Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests" / "python"))

from render_scenes import gold_bug_scene  # noqa: E402

ALL_PASSES = ["Depth", "Mist", "Position", "Normal", "Vector", "UV", "IndexOB", "IndexMA",
              "CryptoObject", "CryptoMaterial", "CryptoAsset"]
LIGHT_PASSES = ["DiffDir", "DiffInd", "DiffCol", "GlossDir", "GlossInd", "GlossCol", "TransDir", "TransInd",
                "TransCol", "Emit", "Env", "AO"]


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--size", type=int, default=384)
    parser.add_argument("--samples", type=int, default=16)
    parser.add_argument("--runs", type=int, default=5)
    parser.add_argument("--mode", default="hybrid")
    parser.add_argument("--threads", type=int, default=0, help="0: all cores; 1 is steadiest on a shared machine")
    args = parser.parse_args()
    scene = gold_bug_scene(args.size, args.size)
    base = {"samples": args.samples, "mode": args.mode, "hybrid_passes": False, "threads": args.threads}
    spectral_exr = str(pathlib.Path(tempfile.mkdtemp()) / "passes_overhead.exr")
    configs = {
        "no passes": base,
        "all passes": dict(base, passes=ALL_PASSES, cryptomatte_levels=6, hybrid_passes=True),
        "+ light passes": dict(base, passes=ALL_PASSES + LIGHT_PASSES, cryptomatte_levels=6, hybrid_passes=True),
        "+ light + spectral EXR": dict(base, passes=ALL_PASSES + LIGHT_PASSES, cryptomatte_levels=6, hybrid_passes=True,
                                       spectral_exr=spectral_exr),
    }
    scene.render(dict(base, samples=1))  # BVH and first-touch costs out of the timings
    times = {name: [] for name in configs}
    for _ in range(args.runs):
        for name, settings in configs.items():
            start = time.process_time()
            scene.render(settings)
            times[name].append(time.process_time() - start)
    reference, fastest = statistics.median(times["no passes"]), min(times["no passes"])
    print(f"gold bug {args.size}x{args.size}, {args.samples} spp, mode {args.mode}, threads {args.threads or 'all'}, "
          f"{args.runs} runs, CPU seconds")
    for name, values in times.items():
        median = statistics.median(values)
        print(f"  {name:26s} median {median:7.3f} s  x{median / reference:.3f}   min {min(values):7.3f} s  "
              f"x{min(values) / fastest:.3f}")


if __name__ == "__main__":
    main()
