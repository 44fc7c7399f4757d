"""`make bench-motion` (never a CI pass/fail): deformation motion blur on a 1M-triangle mesh
against the same mesh static, through morpho_core in one process.

The mesh is a smooth 708 x 708 heightfield (999,698 triangles) under a sun, seen from above at an
angle. Its motion: a travelling wave (amplitude 0.05 on a 10-unit field, triangles 0.014 wide)
and a drift of 0.02, sampled at 3 time steps (Cycles' default 1 motion step: 3 keys) and, for
reference, at 9 (motion steps 3). Measured per run, static and motion scenes alternating: the
BVH build (Scene.prepare inside the first render; `bvh_seconds`) and the frame (`render_seconds`:
tracing and shading, 640 x 360 at 4 samples, the path integrator at bounces 0: direct light with
shadow rays and MIS rays), then the same scene's frame path traced with 4 bounces (every bounce
and shadow ray of a path at its camera ray's time, through the motion-blurred BVH).
Floors (issue 14): BVH build <= 3x the static build, frame <= 1.5x the static frame.

    /usr/bin/python3 bench/bench_motion.py [--runs 5] [--update-docs]
"""
import argparse
import os
import pathlib
import platform
import statistics
import sys

import numpy as np

ROOT = pathlib.Path(__file__).resolve().parents[1]
sys.path.insert(0, str(pathlib.Path(os.environ.get("MORPHO_BUILD_DIR", ROOT / "build")) / "python"))
import morpho_core  # noqa: E402

sys.path.insert(0, str(ROOT / "bench"))
import docs_block  # noqa: E402

GRID = 708            # vertices per side: 707^2 * 2 = 999,698 triangles
SIZE = 5.0            # half extent
WAVE, DRIFT = 0.05, 0.02
SETTINGS = {"samples": 4, "integrator": "path", "max_bounces": 0, "threads": 0}
BOUNCE_SETTINGS = dict(SETTINGS, max_bounces=4)
RESOLUTION = (640, 360)
BUILD_FLOOR, FRAME_FLOOR = 3.0, 1.5


def heightfield():
    """(vertices (V, 3) float32 padded, triangles (T, 3) uint32, xy grids)."""
    axis = np.linspace(-SIZE, SIZE, GRID, dtype=np.float32)
    x, y = np.meshgrid(axis, axis)
    z = 0.4 * np.sin(2.1 * x) * np.cos(1.7 * y) + 0.1 * np.sin(9.0 * x)
    storage = np.zeros((GRID * GRID + 1, 3), np.float32)
    vertices = storage[:-1]
    vertices[:] = np.stack([x.ravel(), y.ravel(), z.ravel()], axis=1)
    i = np.arange(GRID - 1, dtype=np.uint32)
    corner = (i[None, :] + GRID * i[:, None]).ravel()
    quads = np.stack([corner, corner + 1, corner + GRID + 1, corner + GRID], axis=1)
    # Each quad's two triangles next to each other, as Blender's loop triangles come.
    triangles = np.ascontiguousarray(np.stack([quads[:, [0, 1, 2]], quads[:, [0, 2, 3]]], axis=1).reshape(-1, 3),
                                     np.uint32)
    return vertices, triangles


def deformed(vertices, steps):
    """(steps, V, 3) float32 over the shutter, padded by one vertex: a wave travelling in x and
    a drift."""
    storage = np.zeros(steps * len(vertices) * 3 + 3, np.float32)
    out = storage[:-3].reshape(steps, len(vertices), 3)
    for k in range(steps):
        t = k / (steps - 1)
        out[k] = vertices
        out[k, :, 0] += DRIFT * t
        out[k, :, 2] += WAVE * np.sin(6.0 * vertices[:, 0] + 3.0 * t)
    return out


def build_scene(vertices, triangles, motion_vertices=None):
    scene = morpho_core.Scene()
    mesh = scene.add_mesh("field", vertices, triangles, motion_vertices=motion_vertices)
    grey = scene.add_material({"name": "Grey", "elements": [{"type": "diffuse", "color": [0.7, 0.7, 0.7]}]})
    scene.add_instance(mesh, np.eye(4), [grey])
    sun = np.eye(4)
    c, s = np.cos(0.7), np.sin(0.7)
    sun[1:3, 1:3] = [[c, -s], [s, c]]
    scene.add_light({"type": "SUN", "matrix": sun, "color": [1, 1, 1], "strength": 3.0, "angle": 0.02})
    scene.set_world({"color": [0.0, 0.0, 0.0], "strength": 0.0})
    camera = np.eye(4)
    c, s = np.cos(0.85), np.sin(0.85)
    camera[1:3, 1:3] = [[c, -s], [s, c]]
    camera[:3, 3] = (0.0, -7.0, 6.0)
    scene.set_camera({"type": "PERSP", "matrix": camera, "lens": 35.0, "resolution_x": RESOLUTION[0],
                      "resolution_y": RESOLUTION[1], "clip_end": 100.0})
    return scene


def measure(vertices, triangles, motion):
    """(BVH build, frame at bounces 0, frame at 4 bounces) in seconds."""
    scene = build_scene(vertices, triangles, motion)
    stats = scene.render(SETTINGS)["stats"]
    bounced = scene.render(BOUNCE_SETTINGS)["stats"]
    return stats["bvh_seconds"], stats["render_seconds"], bounced["render_seconds"]


def run(runs):
    vertices, triangles = heightfield()
    variants = {"static": None, "3 steps": deformed(vertices, 3), "9 steps": deformed(vertices, 9)}
    times = {name: ([], [], []) for name in variants}
    measure(vertices, triangles, None)  # warm-up: page in the arrays, start the TBB workers
    for _ in range(runs):
        for name, motion in variants.items():
            for series, value in zip(times[name], measure(vertices, triangles, motion)):
                series.append(value)
    medians = {name: tuple(statistics.median(s) for s in series) for name, series in times.items()}
    # Each run's motion time over the same run's static time: robust to the load drifting.
    static = times["static"]
    ratios = {name: tuple(statistics.median(m / s for m, s in zip(mine, base)) for mine, base in zip(series, static))
              for name, series in times.items()}
    return len(triangles), medians, ratios, times


def table(triangles, medians, ratios, runs):
    lines = [
        f"Command: `make bench-motion` (bench/bench_motion.py): a {triangles:,}-triangle smooth heightfield, "
        f"static and deforming (wave {WAVE}, drift {DRIFT}, triangles 0.014 wide), {RESOLUTION[0]}x{RESOLUTION[1]} "
        f"at {SETTINGS['samples']} samples with a sun, path integrator at bounces 0 (shadow and MIS rays) and "
        f"at {BOUNCE_SETTINGS['max_bounces']} bounces, through morpho_core.",
        "",
        "| mesh | BVH build | / static | frame, bounces 0 | / static | frame, 4 bounces | / static |",
        "|------|-----------|----------|------------------|----------|------------------|----------|",
    ]
    for name, (bvh, frame, bounced) in medians.items():
        rb, rf, rg = ratios[name]
        lines.append(f"| {name} | {bvh:.3f} s | {rb:.2f} | {frame:.3f} s | {rf:.2f} | {bounced:.3f} s | {rg:.2f} |")
    build3, frame3, bounced3 = ratios["3 steps"]
    lines += [
        "",
        f"Times: medians of {runs} runs; ratios: medians of each run's motion / static time (static and "
        f"motion alternate in one process). Floors (3 steps): BVH build <= {BUILD_FLOOR:g}x static: "
        f"{'met' if build3 <= BUILD_FLOOR else 'NOT met'} ({build3:.2f}x); frame <= {FRAME_FLOOR:g}x static: "
        f"{'met' if frame3 <= FRAME_FLOOR else 'NOT met'} ({frame3:.2f}x; with 4 bounces {bounced3:.2f}x).",
        f"Machine: {platform.processor() or platform.machine()}, {os.cpu_count()} cores, shared with other "
        "engineers (load above 10 during the run): compare the ratios of one run.",
    ]
    return "\n".join(lines)


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--runs", type=int, default=7)
    parser.add_argument("--update-docs", action="store_true")
    args = parser.parse_args()
    triangles, medians, ratios, times = run(args.runs)
    text = table(triangles, medians, ratios, args.runs)
    print(text)
    print({name: [[round(v, 3) for v in series] for series in pair] for name, pair in times.items()})
    if args.update_docs:
        docs_block.replace_block(ROOT / "docs" / "PERFORMANCE.md", "motion-blur", text,
                                 heading="## Motion blur: deforming 1M-triangle mesh (`make bench-motion`)")


if __name__ == "__main__":
    main()
