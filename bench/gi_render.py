"""Inside Blender (bench/gi.py runs it): the open .blend path traced by Morpho and by Cycles set up
as the same path tracer (scene_kit.cycles_as_path_tracer), at the scene's Light Paths.

    BLENDER_USER_SCRIPTS=build/addon blender -b --factory-startup scene.blend --python-exit-code 1 \
        --python bench/gi_render.py -- --out-dir DIR --scale 0.5 --ladder 4 16 64 --runs 3 \
        --reference-samples 2048

1. References: each engine at --reference-samples, as two renders with seeds 1001 and 1002 at
   half the samples each (their mean is the reference, their difference its noise), saved as
   DIR/<engine>_reference_<0|1>.npy; skipped when the files exist (bench/gi.py keys the folder).
2. The ladder: for each run, for each sample count, Morpho then Cycles (interleaved, so a change
   in the machine's load hits both alike), seed = the run's number, after one untimed warm-up
   render of each engine; every image is saved as DIR/<engine>_<spp>_<run>.npy (float32
   H x W x 4, linear, row 0 at the top): the error of a sample count is averaged over the runs'
   seeds (path-traced error is heavy-tailed: one image's is erratic).

Every render is timed around bpy.ops.render.render() (wall seconds and the process's user + system
CPU seconds): the engine's scene sync/export, BVH, the render and the result write-back; Blender's start-up and the file load are not in it (the script
prints "@@ready" when it starts, so the caller can time them). One line "@@render {json}" per
render (bench/gi.py reads Morpho's phases from the Done line printed before each of its records).
"""
import argparse
import json
import os
import sys
import time

import addon_utils
import bpy

print("@@ready " + json.dumps({"clock": time.time()}), flush=True)
ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "bench"))
from render_result import timed_render as render  # noqa: E402


# The references' seeds differ from the ladder's (0, 1, ...): a render shares its first samples
# with a longer one at the same seed, which would hide part of its error.
REFERENCE_SEEDS = (1001, 1002)


def parse_args():
    argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    parser = argparse.ArgumentParser(prog="blender -b scene.blend --python bench/gi_render.py --")
    parser.add_argument("--out-dir", required=True)
    parser.add_argument("--scale", type=float, default=1.0, help="resolution scale")
    parser.add_argument("--ladder", type=int, nargs="+", default=[4, 16, 64])
    parser.add_argument("--runs", type=int, default=1)
    parser.add_argument("--reference-samples", type=int, default=1024)
    parser.add_argument("--engines", nargs="+", default=["MORPHO", "CYCLES"])
    return parser.parse_args(argv)


def main():
    args = parse_args()
    if addon_utils.enable("morpho", default_set=True) is None:
        raise SystemExit("the Morpho add-on could not be enabled: set BLENDER_USER_SCRIPTS to build/addon")
    scene = bpy.context.scene
    scene.render.resolution_percentage = max(1, round(100 * args.scale))
    width = scene.render.resolution_x * scene.render.resolution_percentage // 100
    height = scene.render.resolution_y * scene.render.resolution_percentage // 100
    os.makedirs(args.out_dir, exist_ok=True)
    common = {"blend": bpy.data.filepath, "width": width, "height": height,
              "bounces": scene.morpho.max_bounces, "integrator": scene.morpho.integrator}
    for engine in args.engines:
        for half, seed in enumerate(REFERENCE_SEEDS):
            path = os.path.join(args.out_dir, f"{engine.lower()}_reference_{half}.npy")
            if os.path.exists(path):
                continue
            seconds, cpu = render(scene, engine, args.reference_samples // 2, seed, save=path)
            print("@@render " + json.dumps(dict(common, engine=engine, role="reference", seed=seed,
                                                samples=args.reference_samples // 2, seconds=seconds,
                                                cpu_seconds=cpu)), flush=True)
    if args.runs:
        for engine in args.engines:   # the first render of each engine in a Blender loads its kernels
            render(scene, engine, 1, 0)
    for run in range(args.runs):
        for samples in args.ladder:
            for engine in args.engines:
                save = os.path.join(args.out_dir, f"{engine.lower()}_{samples}_{run}.npy")
                seconds, cpu = render(scene, engine, samples, run, save=save)
                print("@@render " + json.dumps(dict(common, engine=engine, role="ladder", seed=run, run=run,
                                                    samples=samples, seconds=seconds, cpu_seconds=cpu)), flush=True)


main()
