"""What per-hit upsampling of RGB textures costs in spectral work (issue 11), never a CI test.

    /usr/bin/python3 bench/texture_upsampling.py [--size 160] [--samples 8] [--rounds 5]

Fig. 2a (the plant and the gold-film beetle, build/bench/dumps/fig2a.npz) on a ground plane,
twice: as dumped (constant colours), and textured - the ground and every plant material's
diffuse colour an Image Texture (1024^2 8-bit sRGB, Linear interpolation, world-position
mapping) through the add-on's own exporter (export/materials.material_from_graph). Each
(variant, mode) renders in a fresh process with threads=1, in rgb / hybrid / spectral mode,
the order rotating every round; CPU time (time.process_time) around Scene.render, the first
render (BVH, textures, tables) untimed. In spectral mode every texture lookup is upsampled at
its hit (Jakob-Hanika table, render/bsdf/bsdf_at.cpp); in hybrid the plant stays RGB. Prints
medians and ratios. --profile: the share of the per-hit upsampling's symbols in a perf profile
of the same renders (docs/PERFORMANCE.md, "Per-hit upsampling of textures").
"""
import argparse
import json
import math
import pathlib
import statistics
import subprocess
import sys

import numpy as np

BENCH = pathlib.Path(__file__).resolve().parent
ROOT = BENCH.parent
DUMP = ROOT / "build" / "bench" / "dumps" / "fig2a.npz"
sys.path.insert(0, str(BENCH))
sys.path.insert(0, str(ROOT / "python_addon"))

import scene_io  # noqa: E402
from morpho.export.scene_data import InstanceData, MeshData  # noqa: E402

TEXTURE_SIZE = 1024
PLANT_MATERIALS = ("Stem", "Leaf", "Petal", "Disc", "Leaf vein")


def texture(seed):
    """A colourful 8-bit sRGB texture: smooth colour blobs plus fine stripes (every texel differs
    from its neighbours, as photographs do)."""
    rng = np.random.default_rng(seed)
    y, x = np.mgrid[0:TEXTURE_SIZE, 0:TEXTURE_SIZE] / TEXTURE_SIZE
    pixels = np.zeros((TEXTURE_SIZE, TEXTURE_SIZE, 4), np.float64)
    for c in range(3):
        f = rng.uniform(2.0, 9.0, 2)
        pixels[..., c] = 0.5 + 0.3 * np.sin(2 * math.pi * (f[0] * x + rng.uniform())) * np.cos(2 * math.pi * (f[1] * y))
        pixels[..., c] += 0.15 * np.sin(2 * math.pi * 61.0 * (x + y) + c)
    pixels[..., 3] = 1.0
    return np.ascontiguousarray((np.clip(pixels, 0.0, 1.0) * 255.0 + 0.5).astype(np.uint8))


def textured_material(name, tint, seed, scale):
    """Diffuse (tint x Image Texture at world (x, y) / scale) + a faint glossy, as the dumped plant
    materials are, through the add-on's exporter."""
    from test_shader_compiler import RGBA, SHADER, VALUE, VECTOR, link, node  # the tests' plain-graph helpers
    from morpho.export.materials import material_from_graph

    nodes = {
        "Geometry": node("NEW_GEOMETRY", outputs={"Position": VECTOR}),
        "UV": node("VECT_MATH", {"Vector": (VECTOR, link("Geometry", "Position")), "Vector_001": (VECTOR, (0.0, 0.0, 0.0)),
                                 "Vector_002": (VECTOR, (0.0, 0.0, 0.0)), "Scale": (VALUE, 1.0 / scale)},
                   {"Vector": VECTOR, "Value": VALUE}, {"operation": "SCALE"}),
        "Image": node("TEX_IMAGE", {"Vector": (VECTOR, link("UV", "Vector"))}, {"Color": RGBA, "Alpha": VALUE},
                      {"image": {"name": f"{name} texture", "pixels": texture(seed), "colorspace": "sRGB", "alpha": "STRAIGHT"},
                       "interpolation": "Linear", "extension": "REPEAT", "projection": "FLAT"}),
        "Tint": node("MIX_RGB", {"Fac": (VALUE, 1.0), "Color1": (RGBA, link("Image", "Color")), "Color2": (RGBA, tuple(tint) + (1.0,))},
                     {"Color": RGBA}, {"blend_type": "MULTIPLY", "use_clamp": False}),
        "Diffuse": node("BSDF_DIFFUSE", {"Color": (RGBA, link("Tint", "Color")), "Roughness": (VALUE, 0.0),
                                         "Normal": (VECTOR, (0.0, 0.0, 0.0))}, {"BSDF": SHADER}),
        "Glossy": node("BSDF_GLOSSY", {"Color": (RGBA, (0.04, 0.04, 0.04, 1.0)), "Roughness": (VALUE, 0.4),
                                       "Normal": (VECTOR, (0.0, 0.0, 0.0))}, {"BSDF": SHADER}, {"distribution": "GGX"}),
        "Add": node("ADD_SHADER", {"Shader": (SHADER, link("Diffuse", "BSDF")), "Shader_001": (SHADER, link("Glossy", "BSDF"))},
                    {"Shader": SHADER}),
        "Material Output": node("OUTPUT_MATERIAL", {"Surface": (SHADER, link("Add", "Shader"))}),
    }
    desc, warnings = material_from_graph(name, {"output": "Material Output", "nodes": nodes})
    assert not warnings, warnings
    return desc


def scene_variant(textured):
    data, _ = scene_io.load_scene_data(DUMP)
    vertices = np.concatenate([m.vertices for m in data.meshes.values()])
    lo, hi = vertices.min(axis=0), vertices.max(axis=0)
    half = 3.0 * float(np.max(hi - lo))
    centre = 0.5 * (lo + hi)
    ground = np.array([(-half, -half, 0.0), (half, -half, 0.0), (half, half, 0.0), (-half, half, 0.0)], np.float32)
    ground[:, :2] += centre[:2]
    ground[:, 2] = lo[2]
    data.meshes["Ground#g"] = MeshData(name="Ground", vertices=ground, triangles=np.array([[0, 1, 2], [0, 2, 3]], np.uint32))
    data.instances.append(InstanceData(mesh_key="Ground#g", matrix=np.eye(4), material_keys=["Ground"], name="Ground"))
    ground_colour = [0.45, 0.38, 0.3]
    data.materials["Ground"] = {"name": "Ground", "elements": [{"type": "diffuse", "color": ground_colour, "weight": 1.0}]}
    if textured:
        scale = float(np.max(hi - lo))
        data.materials["Ground"] = textured_material("Ground", ground_colour, 100, scale)
        for seed, name in enumerate(PLANT_MATERIALS):
            diffuse = data.materials[name]["elements"][0]
            data.materials[name] = textured_material(name, [min(1.0, 2.0 * c) for c in diffuse["color"]], seed, 0.2 * scale)
    return data


CHILD = r'''
import json, sys, time
bench, build, textured, mode, size, samples, renders = sys.argv[1:8]
sys.path.insert(0, build); sys.path.insert(0, bench); sys.path.insert(0, bench + "/../tests/python")
import morpho_core, scene_io, texture_upsampling as tu
data = scene_io.with_resolution(tu.scene_variant(textured == "1"), int(size), int(size))
settings = dict(data.settings, mode=mode, samples=int(samples), threads=1)
settings.pop("spectral_exr", None)
scene = scene_io.build_core_scene(morpho_core, data)
scene.render(dict(settings, samples=1))
out = []
for _ in range(int(renders)):
    cpu = time.process_time()
    result = scene.render(settings)
    out.append(time.process_time() - cpu)
print(json.dumps({"cpu": out, "spectral_share": result["stats"].get("spectral_share")}))
'''


# What the per-hit upsampling is made of, by symbol (an unstripped module names them; with LTO
# the sigmoid loop is inlined into lobe_tint / bsdf_at's caller).
UPSAMPLING_SYMBOLS = r"JakobHanika|upsampled_reflectance|lobe_tint|arena_allocate|sigmoid"


def profile(args):
    """perf profile of the textured scene in each mode: the share of the upsampling symbols."""
    import re

    sys.path.insert(0, args.build)
    sys.path.insert(0, str(ROOT / "tests" / "python"))
    import morpho_core
    import profile_render

    data = scene_io.with_resolution(scene_variant(True), args.size, args.size)
    scene = scene_io.build_core_scene(morpho_core, data)
    for mode in ("hybrid", "spectral"):
        settings = dict(data.settings, mode=mode, samples=args.samples, threads=1)
        scene.render(dict(settings, samples=1))
        _, report = profile_render.profile(lambda: [scene.render(settings) for _ in range(args.rounds)])
        _, symbols = profile_render.parse_report(report)
        total = sum(p for p, _, _ in symbols)
        upsampling = [(p, s) for p, _, s in symbols if re.search(UPSAMPLING_SYMBOLS, s)]
        print(f"{mode}: {sum(p for p, _ in upsampling):.1f} % of {total:.1f} % sampled in upsampling symbols")
        for percent, symbol in upsampling[:8]:
            print(f"  {percent:5.2f}%  {symbol[:90]}")
        print("  top:")
        for percent, dso, symbol in symbols[:12]:
            print(f"  {percent:5.2f}%  {symbol[:80]}  ({dso})")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--size", type=int, default=160)
    parser.add_argument("--samples", type=int, default=8)
    parser.add_argument("--rounds", type=int, default=5)
    parser.add_argument("--build", default=str(ROOT / "build" / "python"))
    parser.add_argument("--profile", action="store_true", help="perf profile instead of timings (needs perf; "
                        "an unstripped module via --build names the symbols)")
    args = parser.parse_args()
    if args.profile:
        profile(args)
        return
    runs = [(t, m) for t in ("0", "1") for m in ("rgb", "hybrid", "spectral")]
    times = {r: [] for r in runs}
    share = {}
    for r in range(args.rounds):
        k = r % len(runs)
        for variant in runs[k:] + runs[:k]:
            run = subprocess.run([sys.executable, "-c", CHILD, str(BENCH), args.build, *variant, str(args.size),
                                  str(args.samples), "1"], capture_output=True, text=True, check=True)
            out = json.loads(run.stdout)
            times[variant] += out["cpu"]
            share[variant] = out["spectral_share"]
    median = {r: statistics.median(v) for r, v in times.items()}
    print(f"Fig. 2a + ground, {args.size}^2, {args.samples} spp, threads=1, {args.rounds} interleaved rounds "
          "(CPU s, median)")
    print("| scene | rgb | hybrid | spectral | hybrid / rgb | spectral / hybrid | spectral shading share (hybrid) |")
    print("|---|---|---|---|---|---|---|")
    for t, label in (("0", "constant colours"), ("1", "textured (6 images)")):
        rgb, hyb, spe = (median[(t, m)] for m in ("rgb", "hybrid", "spectral"))
        print(f"| {label} | {rgb:.3f} | {hyb:.3f} | {spe:.3f} | {hyb / rgb:.3f} | {spe / hyb:.3f} | "
              f"{share[(t, 'hybrid')]:.3f} |")
    print("raw:", json.dumps({f"{t}/{m}": v for (t, m), v in times.items()}))


if __name__ == "__main__":
    main()
