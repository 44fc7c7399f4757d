"""A split frame's fixed cost per tile (docs/FARM.md "Measured costs"): the CPU seconds of a
whole `morpho-farm task` of a corner tile of the 4K frame at 1 spp (sky: almost nothing is
traced, so what it measures is what every tile pays: the task process, the tile's Python,
reading the export, building the scene, the BVH, the films, writing the tile), for this build
and optionally a baseline build, interleaved run by run.

    /usr/bin/python3 bench/farm_tile_fixed_cost.py [--runs 9] [--tiles 1,4] [--scene fig1_4k_hdr]
        [--baseline-farm /work/base/main-dcd38aa/farm/morpho-farm
         --baseline-addon /work/base/main-dcd38aa/morpho_addon.zip]

Each build gets a job directory of its own (morpho-farm submit --dry-run of
build/farm-bench/scenes/fig1_4k.blend, 4x4 tiles, 1 spp; bench/farm_bench.py makes the scene),
its export task is run once, then its tile tasks (task indices --tiles: 1 = tile 0x0, 4 = tile
3x0) are run outside Slurm, one after the other, alternating the builds. CPU: getrusage of the
children (the batch script's shell, the task process and the tile it forks), user + sys. --scene fig1_4k_hdr: the same
frame under an HDR world (a 1024 x 512 EXR sky with a sun), whose importance map a render
builds (the export builds it once for every tile since session 9).
"""
import argparse
import json
import os
import pathlib
import re
import resource
import shutil
import statistics
import subprocess
import sys
import tempfile

ROOT = pathlib.Path(__file__).resolve().parents[1]
SCENES = ROOT / "build" / "farm-bench" / "scenes"


def children_cpu():
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    return usage.ru_utime + usage.ru_stime


def prepare(name, farm, addon, root, scene):
    """A dry-run job of the 4K frame in 4x4 tiles at 1 spp, its export done: its directory."""
    job = root / name
    subprocess.run([sys.executable, str(farm), "submit", "--blend", str(scene), "--frames", "1", "--tiles", "4x4",
                    "--samples", "1", "--output", str(root / f"{name}_out" / "f_####"), "--addon", str(addon),
                    "--job-dir", str(job), "--dry-run"], check=True, stdout=subprocess.DEVNULL)
    subprocess.run([sys.executable, str(job / "tool" / "morpho-farm"), "task", str(job), "0"], check=True,
                   stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    return job


def batch_script(job, index):
    """(the job array's sbatch script that runs task `index`, its SLURM_ARRAY_TASK_ID)."""
    for script in sorted(job.glob("render_*.sbatch")):
        text = script.read_text()
        count = int(re.search(r"--array=0-([0-9]+)", text).group(1)) + 1
        offset = int(re.search(r"SLURM_ARRAY_TASK_ID \+ ([0-9]+)", text).group(1))
        if offset <= index < offset + count:
            return script, index - offset
    raise SystemExit(f"{job}: no batch script runs task {index}")


def run_tile(job, index):
    """CPU seconds of one tile task, run by its batch script's command line as Slurm runs it
    (`sh render_N.sbatch` with the task's SLURM_ARRAY_TASK_ID: the shell, the task's Python with
    the options the script gives it, the tile it forks)."""
    script, array_index = batch_script(job, index)
    before = children_cpu()
    subprocess.run(["/bin/sh", str(script)], check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                   env=dict(os.environ, SLURM_ARRAY_TASK_ID=str(array_index)))
    cpu = children_cpu() - before
    manifest = json.loads((job / "job.json").read_text())
    record = json.loads((job / "state" / f"{manifest['tasks'][index]['name']}.json").read_text())
    if record.get("state") != "done":
        raise SystemExit(f"{job}: task {index} {record.get('state')}: {record.get('message')}")
    return cpu


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--runs", type=int, default=9)
    parser.add_argument("--tiles", default="1,4", help="task indices of the tiles (1: 0x0, 4: 3x0)")
    parser.add_argument("--farm", default=str(ROOT / "farm" / "morpho-farm"))
    parser.add_argument("--addon", default=str(ROOT / "build" / "morpho_addon.zip"))
    parser.add_argument("--scene", default="fig1_4k", choices=["fig1_4k", "fig1_4k_hdr"])
    parser.add_argument("--baseline-farm")
    parser.add_argument("--baseline-addon")
    args = parser.parse_args()
    scene = SCENES / f"{args.scene}.blend"
    if not scene.exists():
        import farm_bench
        farm_bench.make_scenes()
    builds = [("this", args.farm, args.addon)]
    if args.baseline_farm:
        builds.append(("baseline", args.baseline_farm, args.baseline_addon))
    tiles = [int(n) for n in args.tiles.split(",")]
    root = pathlib.Path(tempfile.mkdtemp(prefix="farm-fixed-"))
    try:
        jobs = {name: prepare(name, farm, addon, root, scene) for name, farm, addon in builds}
        load_before = os.getloadavg()[0]
        cpu = {name: [] for name in jobs}
        for _ in range(args.runs):
            for index in tiles:
                for name, job in jobs.items():
                    cpu[name].append(run_tile(job, index))
        load_after = os.getloadavg()[0]
    finally:
        shutil.rmtree(root, ignore_errors=True)
    for name, values in cpu.items():
        print(f"{name:9s} tile task CPU s: median {statistics.median(values):.3f}  "
              f"(min {min(values):.3f}, max {max(values):.3f}, {len(values)} runs)")
    if len(cpu) == 2:
        ratio = statistics.median(cpu["this"]) / statistics.median(cpu["baseline"])
        print(f"this / baseline: {ratio:.3f}")
    print(f"load average before / after: {load_before:.1f} / {load_after:.1f}")


if __name__ == "__main__":
    main()
