"""Inside Blender: timed F12 renders of the open .blend with Morpho or Cycles (benchmarks only).

    BLENDER_USER_SCRIPTS=build/addon blender -b --factory-startup scene.blend --python-exit-code 1 \
        --python bench/blender_render.py -- --engine CYCLES --samples 64 --seeds 0 1 --runs 1 \
        [--save-dir DIR] [--max-depth 8] [--mode hybrid ...]

Each render is timed around bpy.ops.render.render() (scene sync/export, BVH, rendering and the
result write-back; not Blender's start-up or file load) and reported as one line
"@@render {json}". With --save-dir the combined pass of each seed's first run is saved as
DIR/<engine>_<seed>.npy (float32 H x W x 4, linear, row 0 at the top).

Cycles is set up as the counterpart of Morpho's light transport: CPU, no denoising, no adaptive
sampling, a 1-pixel box filter (Morpho's pixel footprint), no diffuse bounces (Morpho gathers
direct light and the world at each hit), glossy and transmission bounces = Morpho's max depth.
"""
import argparse
import json
import os
import sys
import time

import addon_utils
import bpy

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from render_result import save_combined  # noqa: E402
sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "blend_scenes"))
import scene_kit  # noqa: E402


def parse_args():
    argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    parser = argparse.ArgumentParser(prog="blender -b scene.blend --python bench/blender_render.py --")
    parser.add_argument("--engine", choices=("MORPHO", "CYCLES"), required=True)
    parser.add_argument("--samples", type=int, help="samples per pixel (default: the scene's Morpho samples)")
    parser.add_argument("--seeds", type=int, nargs="+", default=[0])
    parser.add_argument("--runs", type=int, default=1, help="renders per seed")
    parser.add_argument("--save-dir")
    parser.add_argument("--max-depth", type=int, help="Morpho max depth / Cycles glossy bounces "
                        "(default: the scene's Morpho max depth)")
    parser.add_argument("--integrator", choices=("PATH", "WHITTED"),
                        help="Morpho's integrator (default: the scene's); Cycles is set up as its counterpart: "
                        "PATH as the same path tracer at the scene's Light Paths (scene_kit.cycles_as_path_tracer), "
                        "WHITTED (the default for Cycles) with no diffuse bounces")
    parser.add_argument("--mode", help="Morpho render mode (default: the scene's)")
    parser.add_argument("--representation", help="Morpho spectral representation (default: the scene's)")
    parser.add_argument("--spectral-samples", type=int)
    return parser.parse_args(argv)


def setup_cycles(scene, samples, max_depth):
    scene.render.engine = "CYCLES"
    cycles = scene.cycles
    cycles.device = "CPU"
    cycles.samples = samples
    cycles.use_adaptive_sampling = False
    cycles.use_denoising = False
    cycles.pixel_filter_type = "BOX"
    cycles.filter_width = 1.0
    cycles.use_animated_seed = False
    cycles.max_bounces = max_depth
    cycles.diffuse_bounces = 0
    cycles.glossy_bounces = max_depth
    cycles.transmission_bounces = max_depth
    cycles.transparent_max_bounces = max_depth
    cycles.volume_bounces = 0
    cycles.caustics_reflective = True
    cycles.caustics_refractive = True
    cycles.sample_clamp_direct = 0.0
    cycles.sample_clamp_indirect = 0.0


def setup_morpho(scene, args):
    scene.render.engine = "MORPHO"
    if args.samples:
        scene.morpho.samples = args.samples
    if args.max_depth is not None:
        scene.morpho.max_depth = args.max_depth
    if args.integrator:
        scene.morpho.integrator = args.integrator
    for name, value in (("mode", args.mode), ("representation", args.representation),
                        ("spectral_samples", args.spectral_samples)):
        if value is not None:
            setattr(scene.morpho, name, value)


def set_seed(scene, engine, seed):
    if engine == "CYCLES":
        scene.cycles.seed = seed
    else:
        scene.morpho.seed = seed


def main():
    args = parse_args()
    scene = bpy.context.scene
    if args.engine == "MORPHO":
        if addon_utils.enable("morpho", default_set=True) is None:
            raise SystemExit("the Morpho add-on could not be enabled: set BLENDER_USER_SCRIPTS to build/addon")
        setup_morpho(scene, args)
    elif args.integrator == "PATH":
        if addon_utils.enable("morpho", default_set=True) is None:   # the Light Paths are scene.morpho's
            raise SystemExit("the Morpho add-on could not be enabled: set BLENDER_USER_SCRIPTS to build/addon")
        scene_kit.cycles_as_path_tracer(scene, args.samples or scene.morpho.samples)
    else:
        depth = args.max_depth if args.max_depth is not None else getattr(getattr(scene, "morpho", None), "max_depth", 8)
        setup_cycles(scene, args.samples or 16, depth)
    samples = scene.cycles.samples if args.engine == "CYCLES" else scene.morpho.samples
    for seed in args.seeds:
        for run in range(args.runs):
            set_seed(scene, args.engine, seed)
            start = time.perf_counter()
            bpy.ops.render.render()
            seconds = time.perf_counter() - start
            record = {"engine": args.engine, "seed": seed, "run": run, "samples": samples,
                      "seconds": seconds, "width": scene.render.resolution_x * scene.render.resolution_percentage // 100,
                      "height": scene.render.resolution_y * scene.render.resolution_percentage // 100}
            if args.save_dir and run == 0:
                record["image"] = os.path.join(args.save_dir, f"{args.engine.lower()}_{seed}.npy")
                save_combined(record["image"])
            print("@@render " + json.dumps(record), flush=True)


main()
