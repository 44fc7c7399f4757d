"""Inside Blender: the global illumination scenes of blend_scenes/ (Cornell box, interior, Fig. 2a
without the insect, and textured Fig. 2a without the insect: image textures with alpha cut-outs,
a normal map and the procedural HDR world, its files written into <out_dir>/textures) built
small, rendered with Morpho's path integrator and with Cycles set up as a plain NEE + MIS path
tracer (shared/TOOLCHAIN.md, "Comparing with Cycles when light bounces"), both at the scene's 8
bounces of every kind.

Each engine renders every case twice, with seeds 0 and 1 at half the samples each: the mean of
the two is the image, their difference measures its noise (the scene's structure cancels in it).
Saved as <out>/<case>_<engine>_<seed>.npy (float32 H x W x 4, row 0 = top). Cycles' renders are
kept in <cache> under a key of everything they depend on (the scene scripts, this script, the
case, Blender's version): a second run renders only Morpho. results.json lists the cases, their
settings, render seconds and errors.

Usage: blender -b --factory-startup --python gi_parity_cases.py -- <out_dir> <cache_dir> [case ...]
"""

import pathlib
import shutil
import sys
import time

import bpy
import numpy as np

HERE = pathlib.Path(__file__).resolve().parent
BLEND_SCENES = HERE.parents[2] / "blend_scenes"
sys.path.insert(0, str(HERE))
sys.path.insert(0, str(BLEND_SCENES))
import kit  # noqa: E402
import scene_kit  # noqa: E402

SEEDS = (0, 1)
# case -> (scene script, extra arguments, width, height, Morpho samples, Cycles samples), each
# engine's samples split over the two seeds.
CASES = {
    "cornell": ("cornell", (), 64, 64, 256, 256),
    "interior": ("interior", (), 80, 60, 256, 256),
    "fig2a_no_insect": ("fig2a", ("--no-insect",), 96, 96, 128, 128),
    "fig2a_textured_no_insect": ("fig2a_textured", ("--no-insect",), 96, 96, 128, 128),
}
# Fig. 2a is mostly sky: with a transparent film the blocks hold the plant's light only.
TRANSPARENT = {"fig2a_no_insect", "fig2a_textured_no_insect"}


def _unlink(socket_name, node_type):
    """A Morpho-only variant: every `node_type` node's input `socket_name` unlinked."""
    def variant(scene):
        for material in bpy.data.materials:
            for node in material.node_tree.nodes if material.node_tree else ():
                if node.bl_idname == node_type:
                    for link in list(node.inputs[socket_name].links):
                        material.node_tree.links.remove(link)
    return variant


def _grey_world(scene):
    """The HDR replaced by a constant world of its mean colour."""
    world = scene.world
    background = world.node_tree.nodes["Background"]
    for link in list(background.inputs["Color"].links):
        world.node_tree.links.remove(link)
    background.inputs["Color"].default_value = (0.4, 0.45, 0.55, 1.0)


# Morpho renders of a case with one textured part taken away (written as <case>_<variant>_morpho_<seed>):
# the test checks that the parity check sees each one. (The normal map's veins change no block
# mean beyond the noise at 96 x 96: tests/blender/test_blender_parity.py checks it on its own.)
VARIANTS = {"fig2a_textured_no_insect": {"no_alpha": _unlink("Alpha", "ShaderNodeBsdfPrincipled"),
                                         "no_hdr": _grey_world}}


def build(case, out):
    script, extra, width, height, samples, _ = CASES[case]
    module = __import__(script)
    argv = ["--output", "unused.blend", "--width", str(width), "--height", str(height),
            "--samples", str(samples // len(SEEDS)), "--texture-dir", str(out / "textures"), *extra]
    if script.startswith("fig2a"):
        import bug_scene
        args = scene_kit.parse_args(argv, module.FIGURE.description, module.FIGURE.samples)
        bug_scene.build(module.FIGURE, args)
        scene_kit.light_paths(bpy.context.scene)       # Fig. 2a with GI
    else:
        module.build(scene_kit.parse_args(argv, module.DESCRIPTION, module.SAMPLES))
    bpy.context.scene.render.film_transparent = case in TRANSPARENT
    return bpy.context.scene


def cache_key(case):
    return kit.cache_key(case, CASES[case], __file__, BLEND_SCENES)


def render(scene, path):
    start = time.perf_counter()
    error = kit.render_exr(scene, str(path.with_suffix(".exr")))
    seconds = time.perf_counter() - start
    if error is None:
        np.save(path.with_suffix(".npy"), kit.load_pixels(str(path.with_suffix(".exr"))))
        path.with_suffix(".exr").unlink()
    return error, seconds


def render_morpho(scene, out, case, samples, result, variant=None):
    """Morpho's two seeds of `scene` as <out>/<case>[_<variant>]_morpho_<seed>.npy."""
    label = f"{variant}_morpho" if variant else "morpho"
    for seed in SEEDS:
        scene.render.engine = "MORPHO"
        scene.morpho.seed = seed
        scene.morpho.samples = samples // len(SEEDS)
        print(f"@@case {case} {label} {seed}", flush=True)
        error, result["seconds"][f"{label}_{seed}"] = render(scene, out / f"{case}_{label}_{seed}")
        if error:
            result["errors"][f"{label}_{seed}"] = error


def run_case(case, out, cache):
    scene = build(case, out)
    _, _, width, height, morpho_samples, cycles_samples = CASES[case]
    result = {"width": width, "height": height, "errors": {}, "seconds": {}, "transparent": case in TRANSPARENT,
              "samples": {"morpho": morpho_samples, "cycles": cycles_samples},
              "bounces": scene.morpho.max_bounces, "integrator": scene.morpho.integrator,
              "variants": sorted(VARIANTS.get(case, {}))}
    render_morpho(scene, out, case, morpho_samples, result)
    key = cache_key(case)
    cached = [cache / f"{key}_cycles_{seed}.npy" for seed in SEEDS]
    result["cycles_cached"] = all(p.exists() for p in cached)
    for seed, path in zip(SEEDS, cached):
        if not path.exists():
            scene_kit.cycles_as_path_tracer(scene, cycles_samples // len(SEEDS), seed)
            print(f"@@case {case} cycles {seed}", flush=True)
            error, result["seconds"][f"cycles_{seed}"] = render(scene, out / f"{case}_cycles_{seed}")
            if error:
                result["errors"][f"cycles_{seed}"] = error
                continue
            shutil.copyfile(out / f"{case}_cycles_{seed}.npy", path)
        else:
            shutil.copyfile(path, out / f"{case}_cycles_{seed}.npy")
    for variant, change in VARIANTS.get(case, {}).items():
        scene = build(case, out)
        change(scene)
        render_morpho(scene, out, case, morpho_samples, result, variant)
    return result


kit.run_cached_cases(run_case, CASES)
