"""Where one farm task's CPU time goes (docs/FARM.md "Where a tile's time goes"): runs Blender
the way a farm tile runs (`blender -b --factory-startup --addons morpho`, one thread, 32-bit ZIP
multilayer EXR) on a scene, rendering the whole frame, one tile of a CxR split, or a 1-pixel
region (what a tile pays that does not depend on its pixels), and prints the CPU seconds
(getrusage, user + sys) of each phase:

    start      Blender's start, the .blend's load and the add-on's registration (until the script runs)
    export     the add-on's export (depsgraph -> plain data)
    build      the core scene from it
    render     the core's render call: BVH, spectral tables, the films, tracing, resolving the films
    write      handing the passes to Blender (foreach_set)
    blender    the rest of Blender's render operator: its render result and the EXR it writes
    exit       Blender's exit (freeing memory), from /usr/bin/time's total

    /usr/bin/python3 bench/farm_task_phases.py SCENE.blend [--region whole|pixel|CxR:I,J] [--samples 1] [--runs 3]
        [--addon-scripts DIR]

The medians of --runs runs, each a fresh Blender. SCENE: e.g. build/farm-bench/scenes/fig1_4k.blend
(made by bench/farm_bench.py).
"""
import argparse
import json
import os
import pathlib
import re
import statistics
import subprocess
import sys
import tempfile

ROOT = pathlib.Path(__file__).resolve().parents[1]
BUILD = pathlib.Path(os.environ.get("MORPHO_BUILD_DIR", ROOT / "build"))
BLENDER = os.environ.get("MORPHO_BLENDER", "blender")

# Runs inside Blender: wraps the add-on's phases with CPU clocks, renders, prints one JSON line.
INSIDE = r'''
import json, resource, sys
import bpy
from morpho.engine import result as result_writer, session


def cpu():
    usage = resource.getrusage(resource.RUSAGE_SELF)
    return usage.ru_utime + usage.ru_stime


START = cpu()
seconds = {}


def timed(phase, function):
    def run(*args, **kwargs):
        begin = cpu()
        try:
            return function(*args, **kwargs)
        finally:
            seconds[phase] = seconds.get(phase, 0.0) + cpu() - begin
    return run


_timed = session.RenderSession._timed
session.RenderSession._timed = lambda self, phase, function, *a, **k: timed(phase, _timed)(self, phase, function, *a, **k)
result_writer.write_passes = timed("write", result_writer.write_passes)

request = json.loads(sys.argv[sys.argv.index("--") + 1])
scene = bpy.context.scene
scene.morpho.samples = request["samples"]
scene.morpho.threads = 0
render = scene.render
render.threads_mode, render.threads = "FIXED", 1
if request["border"]:
    render.use_border = render.use_crop_to_border = True
    render.border_min_x, render.border_max_x, render.border_min_y, render.border_max_y = request["border"]
render.filepath = request["output"]
image = render.image_settings
image.file_format, image.color_depth, image.exr_codec = "OPEN_EXR_MULTILAYER", "32", "ZIP"
begin = cpu()
bpy.ops.render.render(write_still=True)
operator = cpu() - begin
seconds["start"] = START
seconds["blender"] = operator - sum(seconds.get(k, 0.0) for k in ("export", "build", "render", "write"))
print("@@phases " + json.dumps(seconds), flush=True)
'''


def border(region, width, height):
    """Blender's border (min_x, max_x, min_y, max_y) for the region, or None for the whole frame."""
    if region == "whole":
        return None
    if region == "pixel":   # one pixel near the middle, with the farm's half-pixel guard
        x, y = width // 2, height // 2
        return ((x + 0.5) / width, (x + 1.5) / width, (y + 0.5) / height, (y + 1.5) / height)
    match = re.fullmatch(r"(\d+)x(\d+):(\d+),(\d+)", region)
    if not match:
        raise SystemExit(f"--region {region}: whole, pixel or CxR:I,J (tile I,J of C columns x R rows)")
    columns, rows, i, j = map(int, match.groups())
    x0, x1 = i * width // columns, (i + 1) * width // columns
    y0, y1 = j * height // rows, (j + 1) * height // rows
    return ((x0 + 0.5) / width, (x1 + 0.5) / width, (y0 + 0.5) / height, (y1 + 0.5) / height)


def resolution(blend):
    text = subprocess.run([BLENDER, "-b", "--factory-startup", str(blend), "--python-expr",
                           "import bpy; r = bpy.context.scene.render; "
                           "print('@@size', r.resolution_x * r.resolution_percentage // 100, "
                           "r.resolution_y * r.resolution_percentage // 100)"],
                          capture_output=True, text=True).stdout
    width, height = re.search(r"@@size (\d+) (\d+)", text).groups()
    return int(width), int(height)


def run_once(blend, request, script, addon_scripts):
    env = dict(os.environ, BLENDER_USER_SCRIPTS=str(addon_scripts))
    command = ["/usr/bin/time", "-f", "@@time %U %S", BLENDER, "-b", "--factory-startup", "--addons", "morpho",
               str(blend), "--python-exit-code", "1", "--python", script, "--", json.dumps(request)]
    result = subprocess.run(command, capture_output=True, text=True, env=env)
    phases = re.search(r"@@phases (\{.*\})", result.stdout)
    total = re.search(r"@@time ([0-9.]+) ([0-9.]+)", result.stderr)
    if result.returncode != 0 or not phases or not total:
        raise SystemExit(f"blender failed:\n{result.stdout[-3000:]}\n{result.stderr[-2000:]}")
    seconds = json.loads(phases.group(1))
    seconds["total"] = float(total.group(1)) + float(total.group(2))
    seconds["exit"] = seconds["total"] - seconds["start"] - sum(
        seconds.get(k, 0.0) for k in ("export", "build", "render", "write", "blender"))
    return seconds


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("blend")
    parser.add_argument("--region", default="pixel")
    parser.add_argument("--samples", type=int, default=1)
    parser.add_argument("--runs", type=int, default=3)
    parser.add_argument("--addon-scripts", default=str(BUILD / "addon"),
                        help="Blender user scripts folder with the add-on (another build's, to compare)")
    args = parser.parse_args()
    width, height = resolution(args.blend)
    with tempfile.TemporaryDirectory(prefix="morpho-task-phases-") as work:
        script = os.path.join(work, "inside.py")
        pathlib.Path(script).write_text(INSIDE)
        request = {"samples": args.samples, "border": border(args.region, width, height),
                   "output": os.path.join(work, "image")}
        runs = [run_once(args.blend, request, script, args.addon_scripts) for _ in range(args.runs)]
    phases = ("start", "export", "build", "render", "write", "blender", "exit", "total")
    medians = {phase: statistics.median(run.get(phase, 0.0) for run in runs) for phase in phases}
    print(f"{args.blend} {width}x{height}, region {args.region}, {args.samples} spp, CPU seconds, "
          f"median of {args.runs} (1-minute load {os.getloadavg()[0]:.1f}):")
    print(" ".join(f"{phase} {medians[phase]:.3f}" for phase in phases))
    print(json.dumps({"region": args.region, "samples": args.samples, "medians": medians, "runs": runs}))


if __name__ == "__main__":
    sys.exit(main())
