"""The farm's costs (issue 17, docs/FARM.md "Measured costs"), on a single-node Slurm of its own
(build/farm-bench, started and stopped here) through farm/morpho-farm, as a user runs it:

1. Per-task overhead: what a task costs besides tracing. Blender's start and the file's load
   are timed alone; export, build and BVH come from the add-on's status line; the whole
   overhead is the 0-sample intercept of a task's wall time at two sample counts (the same
   frame at S and S/4 samples: wall = overhead + samples x time per sample).
2. Two 1-CPU tasks at once against one after the other (--max-parallel 1): the job's makespan,
   runs interleaved, median ratio. Floor: <= 0.6.
3. A 4K frame whole (one task) against the split frame (4x4: the export, 16 tiles, the merge):
   core time, the CPU seconds of every task (Blender, the tiles' Python, oiiotool and the
   task's own morpho-farm process), so the ratio does not depend on how many cores the other
   users of the machine left us. Floor: <= 1.10. At each of --samples-4k (the first one
   --runs times, whole and tiled interleaved, in alternating order (ABBA); with --baseline-addon/--baseline-farm the same
   for another build, e.g. main's, interleaved with this one), the crossover sample count and
   the estimate for N nodes.

--world hdr puts the 4K frame under an HDR environment (fig1_4k_hdr: its importance map is built
once by the export since session 9, per tile before) and keeps its results apart
(results_hdr.json). Results are kept in build/farm-bench/results.json; docs/FARM.md's block and docs/farm_bench.csv
are written only with --update-docs.

    /usr/bin/python3 bench/farm_bench.py [--samples-4k 4,64] [--runs 3] [--update-docs]
        [--baseline-addon main_addon.zip --baseline-farm main_checkout/farm/morpho-farm]
"""
import argparse
import csv
import datetime
import json
import os
import pathlib
import resource
import statistics
import subprocess
import sys
import time

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
import bench_harness as harness  # noqa: E402
from docs_block import replace_block  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parents[1]
BUILD = pathlib.Path(os.environ.get("MORPHO_BUILD_DIR", ROOT / "build"))
BLENDER = os.environ.get("MORPHO_BLENDER", "blender")
CLUSTER = ROOT / "farm" / "local_cluster.py"
FARM = ROOT / "farm" / "morpho-farm"
WORK = BUILD / "farm-bench"
ADDON = BUILD / "morpho_addon.zip"


def blender(*args, timeout=1800):
    """Runs Blender here; returns (wall seconds, CPU seconds)."""
    env = dict(os.environ, BLENDER_USER_SCRIPTS=str(BUILD / "addon"))
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.perf_counter()
    result = subprocess.run([BLENDER, "-b", "--factory-startup", *map(str, args)], capture_output=True, text=True,
                            env=env, timeout=timeout)
    wall = time.perf_counter() - start
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    if result.returncode != 0 or "Traceback" in result.stdout:
        raise RuntimeError(f"blender {' '.join(map(str, args))} failed:\n{result.stdout[-3000:]}{result.stderr[-2000:]}")
    return wall, (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)


def make_scenes():
    """fig1 (the paper's Gold Bug, ~68k triangles) at 680x680 with frames 1-2, and at 3840x2160."""
    scenes = WORK / "scenes"
    scenes.mkdir(parents=True, exist_ok=True)
    base = scenes / "fig1.blend"
    if not base.exists():
        blender("--python", ROOT / "blend_scenes" / "fig1.py", "--", "--output", base)
    variants = {}
    for name, (width, height, hdr) in {"fig1_small": (680, 680, False), "fig1_4k": (3840, 2160, False),
                                       "fig1_4k_hdr": (3840, 2160, True)}.items():
        path = scenes / f"{name}.blend"
        variants[name] = path
        if path.exists() and path.stat().st_mtime >= base.stat().st_mtime:
            continue
        script = (f"import bpy\ns = bpy.context.scene\ns.render.resolution_x, s.render.resolution_y = {width}, {height}\n"
                  "s.render.resolution_percentage = 100\ns.frame_start, s.frame_end = 1, 2\n"
                  "s.morpho.spectral_exr = ''\n")
        if hdr:   # the world an HDR environment (a 1024 x 512 EXR of sky_model's sky and sun), mapped per render
            script += (f"import sys\nsys.path.insert(0, {str(ROOT / 'blend_scenes')!r})\n"
                       "import scene_kit as kit, sky_model\n"
                       f"kit.hdr_world(s, kit.image_file('Sky', sky_model.equirectangular(sky_model.Sky()), "
                       f"{str(scenes / 'fig1_sky.exr')!r}))\n")
        script += f"bpy.ops.wm.save_as_mainfile(filepath={str(path)!r})\n"
        blender("--addons", "morpho", base, "--python-expr", script)
    return variants


def farm(*args, env=None, tool=FARM):
    result = subprocess.run([sys.executable, str(tool), *map(str, args)], capture_output=True, text=True,
                            env=dict(os.environ, SLURM_CONF=str(WORK / "cluster" / "slurm.conf"), **(env or {})))
    return result


def run_job(blend, name, *options, code=None):
    """Submits and waits; returns the job's task records (state/*.json). `code`: (farm tool,
    add-on zip) to run instead of this checkout's."""
    tool, addon = code or (FARM, ADDON)
    output = WORK / "out" / name
    job = WORK / "jobs" / f"{name}-{time.time_ns()}"
    result = farm("submit", "--blend", blend, "--output", output / "f_####", "--addon", addon, "--job-dir", job,
                  "--wait", "--poll", "0.5", *options, tool=tool)
    if result.returncode != 0:
        raise RuntimeError(f"farm job {name} failed:\n{result.stdout}\n{result.stderr}")
    records = {path.stem: json.loads(path.read_text()) for path in (job / "state").glob("*.json")
               if not path.stem.endswith((".request", ".outputs"))}
    return records


def makespan(records):
    return max(r["finished"] for r in records.values()) - min(r["started"] for r in records.values())


def core_seconds(records):
    return sum(r.get("cpu_seconds", 0.0) for r in records.values())


def median(values):
    return statistics.median(values)


def measure_overhead(scenes, runs, samples):
    """Blender start, file load, the add-on's phases, and the whole per-task overhead (wall and
    CPU seconds)."""
    bare = [blender("--python-expr", "pass") for _ in range(runs)]
    loaded = [blender("--addons", "morpho", scenes["fig1_small"], "--python-expr", "pass") for _ in range(runs)]
    low, high = max(1, samples // 4), samples
    tasks = {low: [], high: []}
    phases = []
    for _ in range(runs):
        for count in (low, high):
            records = run_job(scenes["fig1_small"], f"overhead{count}", "--frames", "1", "--samples", count)
            (record,) = records.values()
            tasks[count].append(record)
            phases.append(record["phases"])
    result = {"samples_low": low, "samples_high": high,
              "export_s": median(p["export"] for p in phases), "build_s": median(p["build"] for p in phases),
              "bvh_s": median(p["bvh"] for p in phases)}
    for kind, column, index in (("wall", "seconds", 0), ("cpu", "cpu_seconds", 1)):
        start, load = median(b[index] for b in bare), median(b[index] for b in loaded)
        at_low = median(r[column] for r in tasks[low])
        at_high = median(r[column] for r in tasks[high])
        per_sample = (at_high - at_low) / (high - low)
        result.update({f"blender_start_{kind}_s": start, f"file_load_{kind}_s": load - start,
                       f"task_low_{kind}_s": at_low, f"task_high_{kind}_s": at_high,
                       f"overhead_{kind}_s": at_low - low * per_sample, f"per_sample_{kind}_s": per_sample})
    return result


def measure_parallel(scenes, runs, samples):
    ratios, parallel, serial = [], [], []
    for _ in range(runs):
        one_by_one = makespan(run_job(scenes["fig1_small"], "serial", "--frames", "1-2", "--samples", samples,
                                      "--max-parallel", "1"))
        together = makespan(run_job(scenes["fig1_small"], "parallel", "--frames", "1-2", "--samples", samples))
        serial.append(one_by_one)
        parallel.append(together)
        ratios.append(together / one_by_one)
    return {"serial_s": median(serial), "parallel_s": median(parallel), "ratio": median(ratios),
            "ratios": ratios, "samples": samples}


def measure_split(scenes, samples, code=None, scene="fig1_4k", split_first=False):
    """One whole 4K frame (one 2-CPU task) and the same frame split in 4x4: the frame's export
    (Blender), 16 one-CPU tiles (plain Python) and the merge (plain Python, or Blender for builds
    before the merge without Blender). `scene`: fig1_4k, or fig1_4k_hdr (under an HDR world).
    `split_first`: the split frame runs before the whole one (measure_tiles alternates the order,
    so that a load that rises or falls during a set does not favour one side)."""
    def whole_job():
        return run_job(scenes[scene], "whole4k", "--frames", "1", "--samples", samples, "--cpus-per-task", "2",
                       code=code)

    def split_job():
        return run_job(scenes[scene], "tiles4k", "--frames", "1", "--samples", samples, "--tiles", "4x4", code=code)

    if split_first:
        tiles = split_job()
        whole = whole_job()
    else:
        whole = whole_job()
        tiles = split_job()
    (whole_record,) = whole.values()
    tile_records = [r for name, r in tiles.items() if "_tile_" in name]
    merge_record = next(r for name, r in tiles.items() if name.endswith("_merge"))
    export_record = next((r for name, r in tiles.items() if name.endswith("_export")), {})
    phases = [r.get("phases", {}) for r in tile_records]
    values = {
        "whole_core_s": core_seconds(whole), "whole_wall_s": whole_record["seconds"],
        "export_core_s": export_record.get("cpu_seconds", 0.0),
        "tiles_core_s": sum(r["cpu_seconds"] for r in tile_records), "merge_core_s": merge_record.get("cpu_seconds", 0.0),
        "merge_wall_s": merge_record["seconds"], "tiles_makespan_s": makespan(tiles),
        "tile_wall_s": median(r["seconds"] for r in tile_records),
        "tile_core_s": median(r["cpu_seconds"] for r in tile_records), "samples": samples,
        "tile_read_s": median(p.get("export", 0.0) for p in phases),
        "tile_build_s": median(p.get("build", 0.0) for p in phases),
        "tile_bvh_s": median(p.get("bvh", 0.0) for p in phases),
        "tile_render_s": median(p.get("render", 0.0) for p in phases),
    }
    values["split_core_s"] = values["export_core_s"] + values["tiles_core_s"] + values["merge_core_s"]
    values["extra"] = values["split_core_s"] / values["whole_core_s"] - 1.0
    return values


def median_split(runs):
    """The median of each value over interleaved runs (the extra: the median of the runs'
    extras, each the ratio of one pair of a whole and a split frame run next to each other),
    with the spread of those per-pair extras: quartiles, and how many pairs are above the floor."""
    keys = [key for key in runs[0] if key != "samples" and all(key in run for run in runs)]
    out = {key: median(run[key] for run in runs) for key in keys}
    extras = [run["extra"] for run in runs]
    out.update(samples=runs[0]["samples"], runs=len(runs), extras=extras, above_floor=sum(e > 0.10 for e in extras))
    if len(extras) >= 4:
        out["extra_quartiles"] = statistics.quantiles(extras, n=4)[::2]   # the first and third
    return out


def measure_tiles(scenes, samples_list, runs, baseline=None, runs_high=1, baseline_high=False, scene="fig1_4k"):
    """At the first sample count `runs` interleaved runs (of this build and the baseline's),
    at the others `runs_high` runs of this build (and, with `baseline_high`, of the baseline's,
    interleaved): the issue's poster case costs minutes per run here."""
    rows = []
    for index, samples in enumerate(samples_list):
        with_baseline = baseline and (index == 0 or baseline_high)
        builds = [("this", None)] + ([("baseline", baseline)] if with_baseline else [])
        measured = {label: [] for label, _ in builds}
        for run in range(runs if index == 0 else runs_high):
            # ABBA: every other run the split frame goes first and the builds swap places, so a
            # drifting load (this VM's neighbours) weighs on both sides alike
            for label, code in (builds if run % 2 == 0 else builds[::-1]):
                measured[label].append(measure_split(scenes, samples, code, scene, split_first=run % 2 == 1))
                print("tiles", label, json.dumps(measured[label][-1]), flush=True)
        rows += [dict(median_split(measured[label]), build=label) for label, _ in builds]
    return {"rows": rows}


def crossover(rows):
    """The sample count from which 16 tiles cost <= 10 % more, from this build's rows: the whole
    frame's core time is a + b * spp (the lowest and highest sample counts), the tiles' extra a
    constant c, measured at the lowest sample count (its runs' medians: there the run-to-run
    noise of CPU time on a shared machine, a few per cent of the frame, is smallest in core
    seconds): c / (a + b * spp) <= 0.1."""
    mine = sorted((row for row in rows if row["build"] == "this"), key=lambda row: row["samples"])
    if len(mine) < 2:
        return None
    low, high = mine[0], mine[-1]
    b = (high["whole_core_s"] - low["whole_core_s"]) / (high["samples"] - low["samples"])
    a = low["whole_core_s"] - b * low["samples"]
    c = split_core(low) - low["whole_core_s"]
    return {"a": a, "b": b, "extra_core_s": c, "samples": max(0.0, (c / 0.10 - a) / b), "at": low["samples"]}


def split_core(row):
    """Core seconds of a split frame: export, tiles, merge (rows of older builds: no export)."""
    return row.get("export_core_s", 0.0) + row["tiles_core_s"] + row["merge_core_s"]


def node_estimates(tiles, nodes=(1, 2, 4, 8, 16), cores=2):
    """Wall time of the 4K frame on N idle nodes of `cores` cores each (this machine's), from
    the measured core seconds of `tiles`: the whole frame on one node (its Blender start, load
    and export on one core, the export task's core seconds; the rest on all) against the split
    frame's chain: the export (one core), 16 one-core tiles `cores` at a time per node, then the
    merge (one core)."""
    fixed = tiles.get("export_core_s", 0.0)
    whole = fixed + (tiles["whole_core_s"] - fixed) / cores
    tile = tiles["tiles_core_s"] / 16.0
    rows = []
    for n in nodes:
        rounds = -(-16 // (n * cores))
        wall = fixed + rounds * tile + tiles["merge_core_s"]
        rows.append((n, wall, whole / wall))
    return whole, rows


def report(results):
    overhead, parallel, tiles = (results[part]["values"] for part in PARTS)
    mine = sorted((row for row in tiles["rows"] if row["build"] == "this"), key=lambda row: row["samples"])
    poster = mine[-1]
    whole, rows = node_estimates(poster)
    cross = crossover(tiles["rows"])
    lines = [
        f"Per-task overhead (fig1, 680x680, one task on the farm; median of {results['overhead']['runs']}; export, build "
        "and BVH from the add-on's status line, wall):",
        "",
        "| seconds | Blender start | file load + add-on | export | build | BVH | whole overhead | per sample |",
        "|---|---:|---:|---:|---:|---:|---:|---:|",
        *[f"| {kind} | {overhead[f'blender_start_{kind}_s']:.2f} | {overhead[f'file_load_{kind}_s']:.2f} | "
          + (f"{overhead['export_s']:.3f} | {overhead['build_s']:.3f} | {overhead['bvh_s']:.3f}" if kind == "wall"
             else " | | ")
          + f" | {overhead[f'overhead_{kind}_s']:.2f} | {overhead[f'per_sample_{kind}_s']:.3f} |"
          for kind in ("wall", "cpu")],
        "",
        f"The whole overhead is the 0-sample intercept of the task's time at {overhead['samples_low']} and "
        f"{overhead['samples_high']} spp (wall {overhead['task_low_wall_s']:.2f} and {overhead['task_high_wall_s']:.2f} s): "
        "everything a task does besides tracing, writing the image included.",
        "",
        f"Two 1-CPU tasks (fig1 680x680, {parallel['samples']} spp): one after the other {parallel['serial_s']:.1f} s, "
        f"at once {parallel['parallel_s']:.1f} s: ratio **{parallel['ratio']:.2f}** (runs: "
        + ", ".join(f"{r:.2f}" for r in parallel["ratios"]) + "); floor <= 0.6: "
        + ("met" if parallel["ratio"] <= 0.6 else "NOT met") + ".",
        "",
        "4K frame (fig1 at 3840x2160) whole (one 2-CPU task) vs split 4x4: the frame's export (Blender), 16 one-CPU "
        "tiles (plain Python + morpho_core) and the merge (plain Python writes the multilayer EXR as Blender writes "
        "it; main's merge, the baseline, is a Blender; the bench frame has no spectral EXR); core seconds (CPU of every "
        "task), medians of the runs interleaved at that sample count:",
        "",
        "| build | spp | runs | whole frame | export | 16 tiles | merge | extra (runs) | one tile (median) |",
        "|---|---:|---:|---:|---:|---:|---:|---:|---:|",
        *[f"| {row['build']} | {row['samples']} | {row['runs']} | {row['whole_core_s']:.1f} | "
          f"{row.get('export_core_s', 0.0):.1f} | {row['tiles_core_s']:.1f} | "
          f"{row['merge_core_s']:.1f} | **{100 * row['extra']:+.1f} %** ("
          + ", ".join(f"{100 * e:+.0f}" for e in row["extras"]) + f") | {row['tile_core_s']:.2f} |"
          for row in tiles["rows"]],
        "",
        "One tile's phases (wall, medians, from its status line): "
        + "; ".join(f"{row['samples']} spp: read the export {row['tile_read_s']:.3f} s, build {row['tile_build_s']:.3f}, "
                    f"BVH {row['tile_bvh_s']:.3f}, render {row['tile_render_s']:.2f} (BVH and tracing), "
                    f"the rest of its {row['tile_core_s']:.2f} CPU s is the task process, Python and morpho_core's start"
                    for row in mine if "tile_render_s" in row) + ".",
        "",
        *(["Floor <= +10 %: " + ", ".join(f"{'met' if row['extra'] <= 0.10 else 'NOT met'} at {row['samples']} spp"
                                           + (f" ({row['above_floor']} of {row['runs']} pairs above +10 %"
                                              + (", quartiles " + " / ".join(f"{100 * q:+.1f}" for q in
                                                                             row["extra_quartiles"])
                                                 if "extra_quartiles" in row else "") + ")"
                                              if "above_floor" in row else "")
                                           for row in tiles["rows"] if row["build"] == "this") + "."]),
        *([f"The split's extra does not depend on the samples (the export's Blender, per tile its Python's start, "
           f"the task process, the export's read, the BVH; the merge's read of the tiles): {cross['extra_core_s']:.1f} core s measured at {cross['at']} spp; with the "
           f"whole frame at {cross['a']:.1f} + {cross['b']:.2f} x spp core s that is +10 % from about "
           f"**{cross['samples']:.0f} spp** for this frame, and {100 * cross['extra_core_s'] / (cross['a'] + 64 * cross['b']):+.1f} % "
           "at 64 spp. A single run's CPU seconds vary by several per cent on the shared machine (other users' "
           "work on the same cores), which at many samples is more than the extra itself."] if cross else []),
        "",
        f"Estimate for N idle nodes of 2 cores, 1-CPU tiles two at a time per node, at {poster['samples']} spp (the "
        f"whole frame on one node, 2 threads: {whole:.0f} s; export, tiles and merge one after the other, from the "
        "core seconds above):",
        "",
        "| nodes | export + 16 tiles + merge, wall | speed-up over the whole frame on one node |",
        "|---:|---:|---:|",
        *[f"| {n} | {wall:.0f} s | {speedup:.1f}x |" for n, wall, speedup in rows],
        "",
        f"{harness.machine_description()}, shared with other engineers; 1-minute load average before and after "
        "each part: " + "; ".join(f"{part} {results[part]['date']} {results[part]['load'][0]:.1f} / "
                                  f"{results[part]['load'][1]:.1f}" for part in PARTS)
        + ". Wall times are noisy; each ratio is of runs interleaved in one part.",
    ]
    return "\n".join(lines)


PARTS = ("overhead", "parallel", "tiles")


def measure_parts(parts, results, results_path, args):
    """Measures `parts` on the bench's own cluster, saving each result as it comes."""
    up = subprocess.run([sys.executable, str(CLUSTER), "up", "--dir", str(WORK / "cluster")])
    if up.returncode != 0:
        sys.exit("the bench cluster did not start")
    # slurmctld restores the jobs of its saved state: an interrupted bench's tasks would hold the
    # node's CPUs (and be timed with ours).
    env = dict(os.environ, SLURM_CONF=str(WORK / "cluster" / "slurm.conf"))
    stale = subprocess.run(["squeue", "-h", "-o", "%A"], capture_output=True, text=True, env=env).stdout.split()
    if stale:
        print(f"cancelling {len(stale)} jobs left by an earlier run", flush=True)
        subprocess.run(["scancel", *stale], env=env)
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline and subprocess.run(["squeue", "-h"], capture_output=True, text=True,
                                                             env=env).stdout.strip():
            time.sleep(1)
    baseline = (args.baseline_farm, args.baseline_addon) if args.baseline_farm else None
    try:
        scenes = make_scenes()
        measure = {"overhead": lambda: measure_overhead(scenes, args.runs, args.samples_small),
                   "parallel": lambda: measure_parallel(scenes, args.runs, args.samples_small),
                   "tiles": lambda: measure_tiles(scenes, args.samples_4k, args.runs, baseline, args.runs_high,
                                                  args.baseline_high, "fig1_4k_hdr" if args.world == "hdr" else "fig1_4k")}
        for part in parts:
            before = os.getloadavg()[0]
            values = measure[part]()
            results[part] = {"values": values, "load": [before, os.getloadavg()[0]], "runs": args.runs,
                             "date": str(datetime.date.today())}
            results_path.write_text(json.dumps(results, indent=1))
            print(part, json.dumps(values), flush=True)
    finally:
        subprocess.run([sys.executable, str(CLUSTER), "down", "--dir", str(WORK / "cluster")])


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--runs", type=int, default=3)
    parser.add_argument("--samples-small", type=int, default=16, help="spp of the 680x680 tasks")
    parser.add_argument("--samples-4k", type=lambda text: [int(n) for n in text.split(",")], default=[4, 64],
                        help="spp of the 4K frame, comma-separated (the first is run --runs times; the tiles' extra "
                             "shrinks as 1/spp)")
    parser.add_argument("--baseline-farm", help="another build's farm/morpho-farm, run interleaved with this one "
                                                "at the first --samples-4k (with --baseline-addon)")
    parser.add_argument("--baseline-addon", help="that build's morpho_addon.zip")
    parser.add_argument("--runs-high", type=int, default=1, help="runs at the --samples-4k after the first")
    parser.add_argument("--baseline-high", action="store_true",
                        help="run the baseline at every --samples-4k, interleaved (default: at the first only)")
    parser.add_argument("--world", choices=["sky", "hdr"], default="sky",
                        help="the 4K frame's world: fig1's own, or an HDR environment (a 1024 x 512 EXR sky and sun, "
                             "whose importance map a render builds); hdr results go to results_hdr.json")
    parser.add_argument("--parts", default=",".join(PARTS),
                        help="which parts to measure (the others' last results, kept in build/farm-bench, are "
                             "reported); '' reports the kept results")
    parser.add_argument("--update-docs", action="store_true",
                        help="write the block in docs/FARM.md and docs/farm_bench.csv (without it only "
                             "build/farm-bench/results.json is written)")
    args = parser.parse_args()
    parts = [part for part in args.parts.split(",") if part]
    if bool(args.baseline_farm) != bool(args.baseline_addon):
        sys.exit("--baseline-farm and --baseline-addon go together")
    unknown = set(parts) - set(PARTS)
    if unknown:
        sys.exit(f"unknown parts {sorted(unknown)}: choose from {PARTS}")
    WORK.mkdir(parents=True, exist_ok=True)
    results_path = WORK / ("results_hdr.json" if args.world == "hdr" else "results.json")
    results = json.loads(results_path.read_text()) if results_path.exists() else {}
    if parts:
        measure_parts(parts, results, results_path, args)
    missing = [part for part in PARTS if part not in results or (part == "tiles" and "rows" not in results[part]["values"])]
    if missing:
        print(f"no results yet for {missing}: run them to get the report")
        return
    text = report(results)
    print(text)
    if args.update_docs:   # a run writes docs/ only when asked: the results stay in build/farm-bench
        write_csv(results, ROOT / "docs" / "farm_bench.csv")
        replace_block(ROOT / "docs" / "FARM.md", "farm-bench", text, heading="## Measured costs")


def write_csv(results, path):
    rows = [{"part": part, "metric": key, "value": value} for part in PARTS
            for key, value in results[part]["values"].items() if not isinstance(value, list)]
    rows += [{"part": "tiles", "metric": f"{row['build']}_{row['samples']}spp_{key}", "value": value}
             for row in results["tiles"]["values"]["rows"] for key, value in row.items()
             if key not in ("build", "samples", "extras")]
    with open(path, "w", newline="") as handle:
        writer = csv.DictWriter(handle, fieldnames=["part", "metric", "value"])
        writer.writeheader()
        writer.writerows(rows)


if __name__ == "__main__":
    main()
