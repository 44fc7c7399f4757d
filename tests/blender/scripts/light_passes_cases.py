"""Inside Blender: the Cornell box of blend_scenes/ (Diffuse walls, a Glossy GGX sphere, an area
light, an emissive panel) built small, with the view layer's light passes on, rendered to
multilayer EXRs by Morpho's path integrator and by Cycles set up as a plain NEE + MIS path tracer
(scene_kit.cycles_as_path_tracer), at `bounces` bounces of every kind, each engine twice (seeds 0
and 1, half the samples each: their difference measures the noise).

Writes <out>/<case>_<engine>_<seed>.exr; Cycles' are kept in <cache> under a key of everything
they depend on. results.json: per case the settings, seconds and errors.

Usage: blender -b --factory-startup --python light_passes_cases.py -- <out_dir> <cache_dir>
"""

import pathlib
import shutil
import sys
import time

import bpy

HERE = pathlib.Path(__file__).resolve().parent
BLEND_SCENES = HERE.parents[2] / "blend_scenes"
sys.path.insert(0, str(HERE))
sys.path.insert(0, str(BLEND_SCENES))
import kit  # noqa: E402
import scene_kit  # noqa: E402

SEEDS = (0, 1)
# case -> (bounces, width, height, samples per engine over both seeds)
CASES = {"cornell_b0": (0, 32, 32, 64), "cornell_b8": (8, 32, 32, 256)}
LIGHT_PASSES = ("diffuse_direct", "diffuse_indirect", "diffuse_color", "glossy_direct", "glossy_indirect",
                "glossy_color", "transmission_direct", "transmission_indirect", "transmission_color", "emit",
                "environment", "ambient_occlusion")


def build(case):
    bounces, width, height, samples = CASES[case]
    import cornell
    argv = ["--output", "unused.blend", "--width", str(width), "--height", str(height),
            "--samples", str(samples // len(SEEDS))]
    cornell.build(scene_kit.parse_args(argv, cornell.DESCRIPTION, cornell.SAMPLES))
    scene = bpy.context.scene
    for name in ("max_bounces", "diffuse_bounces", "glossy_bounces", "transmission_bounces"):
        setattr(scene.morpho, name, bounces)
    layer = scene.view_layers[0]
    for name in LIGHT_PASSES:
        setattr(layer, f"use_pass_{name}", True)
    return scene


def render(scene, path):
    scene.render.filepath = str(path)
    settings = scene.render.image_settings
    settings.file_format = "OPEN_EXR_MULTILAYER"
    settings.color_depth = "32"
    settings.exr_codec = "ZIP"
    start = time.perf_counter()
    try:
        bpy.ops.render.render(write_still=True, scene=scene.name)
    except RuntimeError as error:
        return str(error), time.perf_counter() - start
    return None, time.perf_counter() - start


def run_case(case, out, cache):
    scene = build(case)
    bounces, width, height, samples = CASES[case]
    result = {"bounces": bounces, "width": width, "height": height, "samples": samples, "errors": {}, "seconds": {}}
    for seed in SEEDS:
        scene.render.engine = "MORPHO"
        scene.morpho.seed = seed
        scene.morpho.samples = samples // len(SEEDS)
        error, result["seconds"][f"morpho_{seed}"] = render(scene, out / f"{case}_morpho_{seed}.exr")
        if error:
            result["errors"][f"morpho_{seed}"] = error
    key = kit.cache_key(case, CASES[case], __file__, BLEND_SCENES)
    for seed in SEEDS:
        cached = cache / f"{key}_cycles_{seed}.exr"
        if not cached.exists():
            scene_kit.cycles_as_path_tracer(scene, samples // len(SEEDS), seed)
            error, result["seconds"][f"cycles_{seed}"] = render(scene, out / f"{case}_cycles_{seed}.exr")
            if error:
                result["errors"][f"cycles_{seed}"] = error
                continue
            shutil.copyfile(out / f"{case}_cycles_{seed}.exr", cached)
        else:
            shutil.copyfile(cached, out / f"{case}_cycles_{seed}.exr")
    return result


kit.run_cached_cases(run_case, CASES)
