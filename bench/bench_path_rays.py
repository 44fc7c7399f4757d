"""Path rays against bare Embree on the same rays (issue 10: path rays >= 60 % of the bare
Embree rate). Never a CI test.

    PYTHONPATH=build/python /usr/bin/python3 bench/bench_path_rays.py [--size 160] [--samples 8] [--repeats 3]
        [--scenes box gold fig2a dense]

Fig. 2a (the issue's scene) is read from the dump bench/table1.py writes
(build/bench/dumps/fig2a.npz; `bench/table1.py --scenes fig2a --no-cycles --no-blender-command`),
rendered at --size pixels square with its own settings, --samples samples.

For each scene the path integrator renders (all shading, sampling and spectral work included),
then every ray it traced (camera, bounce and shadow rays, recorded by re-running the render's
tile loop on the same samples: its packets, jitter and wavelength draws) is replayed through bare
rtcIntersect1 / rtcOccluded1 in the same thread arena. Prints both rates and their ratio (the
issue's floor: >= 0.60); the machine is shared, so read ratios, not absolute rates. "cpu ratio"
is the same ratio per process CPU second instead of per wall second: on an oversubscribed machine
the wall times mostly measure the other processes. "packets" is the CPU ratio against a stricter
baseline: the camera rays through rtcIntersect8 in the render's own coherent packets, as the render
traces them. "logged" is the replay's ray count, which equals "rays" (the render's count) when the
replay traced the render's rays.
"""
import argparse
import pathlib
import statistics
import sys

ROOT = pathlib.Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests" / "python"))
sys.path.insert(0, str(ROOT / "bench"))

import numpy as np  # noqa: E402

import morpho_core  # noqa: E402
import scene_io  # noqa: E402
from render_scenes import box_room, gold_bug_scene, rotation_x, translation, uv_sphere  # noqa: E402

FIG2A_DUMP = ROOT / "build" / "bench" / "dumps" / "fig2a.npz"


def fig2a(size):
    """Fig. 2a from its dump at size x size pixels, and its own render settings."""
    if not FIG2A_DUMP.exists():
        # A fresh build has no dump: say how to make it instead of numpy's FileNotFoundError.
        sys.exit(f"{FIG2A_DUMP} is missing: make it with `/usr/bin/python3 bench/table1.py --scenes fig2a "
                 "--no-cycles --no-blender-command` (or leave fig2a out of --scenes)")
    data = scene_io.with_resolution(scene_io.load_scene_data(FIG2A_DUMP)[0], size, size)
    settings = dict(data.settings)
    settings.pop("spectral_exr", None)
    return scene_io.build_core_scene(morpho_core, data), settings


def grid(corner, edge_u, edge_v, n):
    """A parallelogram as an n x n grid of quads (2 n^2 triangles), facing edge_u x edge_v."""
    s = np.linspace(0.0, 1.0, n + 1)
    su, sv = np.meshgrid(s, s, indexing="ij")
    vertices = (np.asarray(corner) + su[..., None] * np.asarray(edge_u) + sv[..., None] * np.asarray(edge_v)).reshape(-1, 3)
    idx = np.arange((n + 1) * (n + 1)).reshape(n + 1, n + 1)
    a, b, c, d = idx[:-1, :-1].ravel(), idx[1:, :-1].ravel(), idx[1:, 1:].ravel(), idx[:-1, 1:].ravel()
    triangles = np.concatenate([np.stack([a, b, c], -1), np.stack([a, c, d], -1)]).astype(np.uint32)
    return vertices.astype(np.float32), triangles


def dense_room(size, walls=250, rings=500):
    """Where traversal weighs more: box_room's walls as 250 x 250 grids and its sphere with 500
    rings (about 1.1 M small triangles instead of 2,300), same materials, lights and camera."""
    scene = morpho_core.Scene()

    def diffuse(rgb):
        return scene.add_material({"elements": [{"type": "diffuse", "color": list(rgb)}]})

    white, red, green = diffuse((0.73, 0.73, 0.73)), diffuse((0.65, 0.05, 0.05)), diffuse((0.12, 0.45, 0.15))
    for name, corner, eu, ev, material in [("floor", (-1, -1, 0), (2, 0, 0), (0, 2, 0), white),
                                           ("ceiling", (-1, -1, 2), (0, 2, 0), (2, 0, 0), white),
                                           ("back", (-1, 1, 0), (2, 0, 0), (0, 0, 2), white),
                                           ("left", (-1, -1, 0), (0, 2, 0), (0, 0, 2), red),
                                           ("right", (1, -1, 0), (0, 0, 2), (0, 2, 0), green)]:
        v, t = grid(corner, eu, ev, walls)
        scene.add_instance(scene.add_mesh(name, v, t), np.eye(4), [material])
    sv, st, sn = uv_sphere(0.4, rings, 2 * rings, centre=(0.35, 0.2, 0.4))
    sphere = scene.add_material({"elements": [{"type": "glossy", "color": [0.9, 0.9, 0.9], "roughness": 0.3,
                                               "fresnel": "none"}]})
    scene.add_instance(scene.add_mesh("sphere", sv, st, corner_normals=sn), np.eye(4), [sphere])
    scene.add_light({"type": "AREA", "matrix": translation(0, 0, 1.98), "energy": 60.0, "size": 0.5})
    scene.set_world({"color": [0, 0, 0]})
    camera = rotation_x(np.pi / 2)
    camera[:3, 3] = (0.0, -3.4, 1.0)
    scene.set_camera({"type": "PERSP", "matrix": camera, "lens": 35.0, "resolution_x": size, "resolution_y": size})
    return scene


SCENES = {
    "box": ("box room (rgb)", lambda size: (box_room(size), {})),
    "gold": ("gold bug (hybrid film)", lambda size: (gold_bug_scene(size, size), {})),
    "fig2a": ("Fig. 2a (hybrid film)", fig2a),
    "dense": ("dense room (rgb, 1.1M)", lambda size: (dense_room(size), {})),
}


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--size", type=int, default=160)
    parser.add_argument("--samples", type=int, default=8)
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--runs", type=int, default=3, help="benchmark runs per scene (median ratio)")
    parser.add_argument("--threads", type=int, default=0)
    parser.add_argument("--scenes", nargs="+", choices=list(SCENES), default=["box", "gold", "fig2a"],
                        help="dense: box room with ~1.1 M small triangles (not in the default set)")
    args = parser.parse_args()
    print(f"{'scene':<24} {'rays':>10} {'logged':>10} {'bounce':>9} {'shadow':>9} {'path Mrays/s':>13} {'bare Mrays/s':>13}"
          f" {'ratio':>6} {'cpu ratio':>9} {'packets':>8}")
    for key in args.scenes:
        name, build = SCENES[key]
        rows = []
        for _ in range(args.runs):
            scene, settings = build(args.size)
            settings.update(samples=args.samples, threads=args.threads)
            rows.append(scene.benchmark_path_rays(settings, args.repeats))
        ratio = statistics.median(r["path_mrays_per_s"] / r["bare_embree_mrays_per_s"] for r in rows)
        cpu_ratio = statistics.median(r["path_cpu_mrays_per_s"] / r["bare_embree_cpu_mrays_per_s"] for r in rows)
        packet_ratio = statistics.median(r["path_cpu_mrays_per_s"] / r["bare_embree_packet_cpu_mrays_per_s"] for r in rows)
        b = rows[-1]
        print(f"{name:<24} {b['rays']:>10} {b['logged_rays']:>10} {b['bounce_rays']:>9} {b['shadow_rays']:>9} "
              f"{statistics.median(r['path_mrays_per_s'] for r in rows):>13.2f} "
              f"{statistics.median(r['bare_embree_mrays_per_s'] for r in rows):>13.2f} {ratio:>6.2f} {cpu_ratio:>9.2f}"
              f" {packet_ratio:>8.2f}")


if __name__ == "__main__":
    main()
