"""Whether a frame split into regions traces what the whole frame traces, and no more: renders a
scene dump (bench/scene_dump.py) whole and as CxR regions in one process (no Blender, one
thread), and prints the rays and shading points of both, the largest pixel difference and the
CPU seconds (getrusage) of both.

    BLENDER_USER_SCRIPTS=build/addon blender -b --factory-startup build/farm-bench/scenes/fig1_4k.blend \\
        --python-exit-code 1 --python bench/scene_dump.py -- /tmp/fig1_4k.npz
    PYTHONPATH=build/python:python_addon /usr/bin/python3 bench/farm_region_rays.py /tmp/fig1_4k.npz [--tiles 4x4] [--samples 1]
"""
import argparse
import json
import pathlib
import resource
import sys

import numpy as np

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
import scene_io  # noqa: E402

import morpho_core as core  # noqa: E402

COUNTS = ("primary_rays", "shadow_rays", "secondary_rays", "shading_points", "spectral_shading_points")


def cpu():
    usage = resource.getrusage(resource.RUSAGE_SELF)
    return usage.ru_utime + usage.ru_stime


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("dump")
    parser.add_argument("--tiles", default="4x4")
    parser.add_argument("--samples", type=int, default=1)
    args = parser.parse_args()
    columns, rows = map(int, args.tiles.split("x"))
    data, _ = scene_io.load_scene_data(args.dump)
    width, height = scene_io.resolution(data)
    scene = scene_io.build_core_scene(core, data)
    settings = dict(data.settings, samples=args.samples, threads=1, rows_bottom_up=False, hybrid_passes=False)
    begin = cpu()
    whole = scene.render(settings)
    whole_cpu = cpu() - begin
    traced, tiles_cpu, worst = dict.fromkeys(COUNTS, 0), 0.0, 0.0
    for j in range(rows):
        for i in range(columns):
            x0, x1 = i * width // columns, (i + 1) * width // columns
            y0, y1 = j * height // rows, (j + 1) * height // rows
            begin = cpu()
            tile = scene.render(dict(settings, region=[x0, y0, x1, y1]))
            tiles_cpu += cpu() - begin
            for key in COUNTS:
                traced[key] += tile["stats"][key]
            worst = max(worst, float(np.abs(tile["combined"] - whole["combined"][y0:y1, x0:x1]).max()))
    print(json.dumps({"frame": [width, height], "tiles": args.tiles, "samples": args.samples,
                      "whole": {key: whole["stats"][key] for key in COUNTS}, "regions": traced,
                      "same_work": traced == {key: whole["stats"][key] for key in COUNTS},
                      "max_abs_diff": worst, "whole_cpu_s": whole_cpu, "regions_cpu_s": tiles_cpu}))


if __name__ == "__main__":
    main()
