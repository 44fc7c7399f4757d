"""Where a split frame's tile task spends its CPU (docs/FARM.md "Where a tile's time goes"):
the frame is exported once, as the farm's export task does it (farm/morpho_farm/blender_task.py
in Blender), then each run is a fresh plain Python that does what farm/morpho_farm/tile_render.py
does, step by step, timing its own CPU seconds (user + sys) and page faults after each: the
interpreter's start, morpho_core (and the libraries it links), the add-on's plain modules,
reading the export (memoryviews) and keeping what the export made once for every tile (an HDR
world's importance map and its image's held MIP levels, as tile_render.py does), building the scene, the BVH and the render's set-up, the
tile's rays and films, and writing the tile's file. (The task
process around it, which forks the tile, is not counted: bench/farm_tile_fixed_cost.py measures
the whole task.) A page fault costs ~10-13 µs of CPU on this VM (session 10), so their counts
say where first touches of memory weigh.

The fresh Python runs as a tile array's batch script starts its task (morpho_farm/cli.py of
--farm: `python3 -S` where its tool_command says so, the tiles' GLIBC_TUNABLES where it has
them) and imports the task's own modules (morpho_farm.task, tile_render) first, so BASE's and
this build's tiles can be compared step by step: --farm BASE/farm --addon BASE/morpho_addon.zip.

    /usr/bin/python3 bench/farm_tile_phases.py build/farm-bench/scenes/fig1_4k.blend \\
        [--tile 4x4:1,1] [--samples 4] [--runs 3] [--farm DIR --addon ZIP|DIR]
"""
import argparse
import json
import os
import pathlib
import statistics
import subprocess
import sys
import tempfile

ROOT = pathlib.Path(__file__).resolve().parents[1]
BUILD = pathlib.Path(os.environ.get("MORPHO_BUILD_DIR", ROOT / "build"))
sys.path.insert(0, str(ROOT / "farm"))
from morpho_farm import spec  # noqa: E402

# Runs in the fresh interpreter, as a tile task's Python runs (no numpy: the export
# read as memoryviews, the core's images as memoryviews): argv = add-on folder, export file,
# region, tile file. The render is split in two: a render of the region's first pixel builds the
# BVH and the render's set-up (what every tile pays whatever it shows), then the region's own
# render (its rays and films; the BVH is kept by the scene, the set-up is made again: ~1 ms).
STEPS = r'''
import resource, sys, time
def cpu():
    r = resource.getrusage(resource.RUSAGE_SELF)
    return r.ru_utime + r.ru_stime, r.ru_minflt
marks = [("python start", *cpu())]
addon, export, region, out, farm = (sys.argv[1], sys.argv[2], [int(v) for v in sys.argv[3].split(",")], sys.argv[4],
                                    sys.argv[5])
sys.path.insert(0, farm)
from morpho_farm import task, tile_render
marks.append(("the task's modules", *cpu()))
sys.path.insert(0, addon.rsplit("/", 1)[0])
from morpho import core_loader
core = core_loader.load_core()
marks.append(("morpho_core", *cpu()))
from morpho.engine import builder, layer_passes
from morpho.export import frame_file
marks.append(("add-on modules", *cpu()))
data, settings, info = frame_file.load_frame_export(export, arrays="memoryview")
if info.get("world_map"):    # as tile_render.py: what the export made once for every tile
    core.keep_world_map(info["world_map"]["key"], info["world_map"]["width"], info["world_map"]["cells"])
for image in info.get("held_images", ()):
    core.keep_image_levels(image["key"], image["channels"], image["colorspace"], image["alpha"], image["associated"],
                           image["levels"])
marks.append(("read the export", *cpu()))
scene = builder.build_scene(core, data)
marks.append(("build", *cpu()))
settings = dict(settings, threads=1)
scene.render(dict(settings, region=[region[0], region[1], region[0] + 1, region[1] + 1]), arrays="memoryview")
marks.append(("BVH + render set-up", *cpu()))
output = scene.render(dict(settings, region=region), arrays="memoryview")
marks.append(("the tile's rays + films", *cpu()))
passes, _ = layer_passes.layer_passes(output, [n for n, _, _ in info["passes"]], info["use_pass_hybrid"])
frame_file.write_plain(out, {"passes": passes, "region": region}, "tile")
marks.append(("write the tile", *cpu()))
print("MARKS " + repr(marks))
print("OIIO", "libOpenImageIO" in open("/proc/self/maps").read())
'''


def tile_process(farm):
    """(interpreter options, environment) of a tile task's Python, as `farm`'s batch scripts
    start it: `-S` and the tiles' GLIBC_TUNABLES where its morpho_farm/cli.py has them."""
    probe = ("import sys; sys.path.insert(0, sys.argv[1]); from morpho_farm import cli; "
             "job = type('Job', (), {'path': lambda self, *p: '/'.join(p)})(); "
             "print(repr((cli.tool_command({'python': 'PY'}, job, 'task').split()[1:2] == ['-S'], "
             "getattr(cli, 'TILE_MALLOC_TUNABLES', None))))")
    run = subprocess.run([sys.executable, "-c", probe, str(farm)], capture_output=True, text=True, check=True)
    no_site, tunables = eval(run.stdout)    # noqa: S307 (our own repr)
    env = dict(os.environ)
    env.pop("GLIBC_TUNABLES", None)
    if tunables:
        env["GLIBC_TUNABLES"] = tunables
    return (["-S"] if no_site else []), env


def job_copies(farm, addon, directory):
    """(farm, add-on folder) copied into `directory` and byte-compiled, as submit puts them in a
    job (its tool/ copy and the unpacked add-on; PYTHONDONTWRITEBYTECODE would otherwise have
    every run compile them again): `addon` a folder (morpho/) or a zip."""
    import compileall
    import shutil
    shutil.copytree(farm, directory / "tool", ignore=shutil.ignore_patterns("__pycache__"))
    if addon.is_dir():
        shutil.copytree(addon, directory / "addon" / "morpho", ignore=shutil.ignore_patterns("__pycache__"))
    else:
        import zipfile
        with zipfile.ZipFile(addon) as archive:
            archive.extractall(directory / "addon")
    for folder in (directory / "tool", directory / "addon"):
        compileall.compile_dir(str(folder), quiet=1)
    return directory / "tool", directory / "addon" / "morpho"


def export_frame(blend, samples, directory):
    """The frame's export, made by the farm's own export script in Blender."""
    width, height = probe_size(blend)
    request = {"mode": "export", "frame": 1, "cpus": 1, "samples": samples, "format": "OPEN_EXR_MULTILAYER",
               "width": width, "height": height, "image_pattern": str(directory / "img_#"),
               "spectral_template": str(directory / "spectral_#"), "outputs": str(directory / "outputs.json"),
               "export_dir": str(directory / "export")}
    (directory / "request.json").write_text(json.dumps(request))
    env = dict(os.environ, BLENDER_USER_SCRIPTS=str(BUILD / "addon"))
    run = subprocess.run(["blender", "-b", "--factory-startup", "--addons", "morpho", str(blend), "--python-exit-code",
                          "1", "--python", str(ROOT / "farm" / "morpho_farm" / "blender_task.py"), "--",
                          str(directory / "request.json")], capture_output=True, text=True, env=env)
    outputs = directory / "outputs.json"
    if run.returncode != 0 or not outputs.exists():
        sys.exit(f"the export failed:\n{run.stdout[-3000:]}")
    layer = json.loads(outputs.read_text())["layers"][0]
    return json.loads(outputs.read_text())["addon"], layer["file"], (width, height)


def probe_size(blend):
    run = subprocess.run(["blender", "-b", "--factory-startup", str(blend), "--python-expr",
                          "import bpy; r = bpy.context.scene.render; "
                          "print('SIZE', r.resolution_x * r.resolution_percentage // 100, "
                          "r.resolution_y * r.resolution_percentage // 100)"], capture_output=True, text=True)
    line = next(line for line in run.stdout.splitlines() if line.startswith("SIZE"))
    return tuple(int(v) for v in line.split()[1:])


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("blend", type=pathlib.Path)
    parser.add_argument("--tile", default="4x4:1,1", help="CxR:column,row of the tile")
    parser.add_argument("--samples", type=int, default=4)
    parser.add_argument("--runs", type=int, default=3)
    parser.add_argument("--farm", type=pathlib.Path, default=ROOT / "farm", help="the farm tool whose tiles to run")
    parser.add_argument("--addon", type=pathlib.Path, help="the add-on (zip or folder) the tile loads; default: the "
                        "export's, this build's")
    args = parser.parse_args()
    grid, _, where = args.tile.partition(":")
    column, row = (int(v) for v in where.split(","))
    with tempfile.TemporaryDirectory(prefix="morpho-tile-phases-") as scratch:
        scratch = pathlib.Path(scratch)
        addon, export, (width, height) = export_frame(args.blend.resolve(), args.samples, scratch)
        rect = next(t for t in spec.tile_rects(width, height, *spec.parse_tiles(grid))
                    if (t["column"], t["row"]) == (column, row))
        region = f"{rect['x0']},{rect['y0']},{rect['x1']},{rect['y1']}"
        farm, addon = job_copies(args.farm.resolve(), (args.addon or pathlib.Path(addon)).resolve(), scratch)
        farm, addon = str(farm), str(addon)
        options, env = tile_process(farm)
        runs = []
        for _ in range(args.runs):
            run = subprocess.run([sys.executable, *options, "-c", STEPS, addon, export, region, str(scratch / "tile.tile"),
                                  farm], capture_output=True, text=True, env=env)
            line = next((line for line in run.stdout.splitlines() if line.startswith("MARKS ")), None)
            if line is None:
                sys.exit(f"the tile failed:\n{run.stdout[-2000:]}{run.stderr[-2000:]}")
            marks = eval(line[6:])   # noqa: S307 (our own repr of (str, float, int) triples)
            oiio_loaded = "OIIO True" in run.stdout
            runs.append([(name, t - (marks[i - 1][1] if i else 0.0), f - (marks[i - 1][2] if i else 0))
                         for i, (name, t, f) in enumerate(marks)])
    print(f"tile {args.tile} of {width}x{height} at {args.samples} spp, CPU seconds and page faults, median of "
          f"{args.runs} (load {os.getloadavg()[0]:.1f}); farm {args.farm}, add-on {args.addon or 'this build'}, python {' '.join(options)}, "
          f"GLIBC_TUNABLES={env.get('GLIBC_TUNABLES', '')}:")
    total = 0.0
    for i, (name, _, _) in enumerate(runs[0]):
        value = statistics.median(run[i][1] for run in runs)
        faults = statistics.median(run[i][2] for run in runs)
        total += value
        print(f"  {name:<24} {value:6.3f}  {faults:6.0f} faults   (runs: {', '.join(f'{run[i][1]:.3f}' for run in runs)})")
    print(f"  {'total':<24} {total:6.3f}")
    print(f"  OpenImageIO loaded by the tile: {'yes' if oiio_loaded else 'no'}")


if __name__ == "__main__":
    main()
