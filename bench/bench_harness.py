"""What the Table 1 and accuracy benchmarks share: timing a core render of dumped scene data,
interleaved medians, running Blender for dumps and whole-command renders, the machine line.

"seconds" of a core render (`time_core_render`) is the wall time of building the core Scene
from the plain data (engine/builder.py), its BVH build, the spectral setup (tables, films, the
"auto" choice) and tracing + film resolve: everything `blender -f 1` spends after the export.
"""
import json
import os
import pathlib
import platform
import re
import statistics
import subprocess
import time

import scene_io

ROOT = pathlib.Path(__file__).resolve().parents[1]
BUILD_DIR = pathlib.Path(os.environ.get("MORPHO_BUILD_DIR", ROOT / "build"))
BLENDER = os.environ.get("MORPHO_BLENDER", "blender")
_DONE = re.compile(r"Done \| (.*)$", re.M)


def core_settings(data, mode, spectral=None, **overrides):
    """The render settings dict of `data` (as exported) in `mode`; `spectral` replaces the
    spectral settings when given, `overrides` other keys (samples, seed, ...). Never writes a
    spectral EXR (that is file I/O, not rendering)."""
    settings = dict(data.settings)
    settings.pop("spectral_exr", None)
    settings["mode"] = mode
    if spectral is not None:
        settings["spectral"] = dict(spectral)
    settings.update(overrides)
    return settings


def time_core_render(core, data, settings):
    """One render of `data` with `settings` on a fresh core Scene: (seconds, result).
    result["phases"] splits the seconds: "build" (core Scene from the plain data), "bvh",
    "setup" (spectral tables, "auto"), "tracing" (the tiles), and "film" (the rest of the render
    call: film buffers, resolving the passes, handing them to numpy); result["cpu_seconds"] is the
    process's CPU time (user + system, every thread) over the same span: on a shared machine what
    the render cost, where the wall seconds also count what other jobs took."""
    start, cpu = time.perf_counter(), time.process_time()
    scene = scene_io.build_core_scene(core, data)
    built = time.perf_counter()
    result = scene.render(settings)
    end = time.perf_counter()
    result["cpu_seconds"] = time.process_time() - cpu
    if result.get("cancelled"):
        raise RuntimeError("the core render was cancelled")
    stats = result["stats"]
    result["phases"] = {"build": built - start, "bvh": stats["bvh_seconds"], "setup": stats["spectral_setup_seconds"],
                        "tracing": stats["render_seconds"]}
    result["phases"]["film"] = (end - built) - stats["bvh_seconds"] - stats["spectral_setup_seconds"] - stats["render_seconds"]
    return end - start, result


def interleaved(jobs, runs, measure, on_result=None):
    """Runs measure(job) `runs` times for every job, round-robin (job 1, job 2, ..., job 1, ...)
    so that a change in the machine's load hits every job alike. Returns {job index: [seconds]}
    and calls on_result(index, run, result) with each run's other output."""
    times = {i: [] for i in range(len(jobs))}
    for run in range(runs):
        for i, job in enumerate(jobs):
            seconds, result = measure(job)
            times[i].append(seconds)
            if on_result is not None:
                on_result(i, run, result)
    return times


def median(values):
    return statistics.median(values) if values else float("nan")


def load_average():
    return os.getloadavg()


def machine_description():
    """CPU model, logical cores, kernel: the line the docs print under each table."""
    model = platform.processor() or "unknown CPU"
    try:
        for line in pathlib.Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                model = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    return f"{model}, {os.cpu_count()} logical cores, Linux {platform.release()}"


def blender_environment():
    env = dict(os.environ)
    env["BLENDER_USER_SCRIPTS"] = str(BUILD_DIR / "addon")
    return env


def run_blender(args, timeout=3600):
    """Runs `blender -b --factory-startup --addons morpho <args>`; returns (wall seconds, output). Raises with the
    output's tail when Blender fails or prints a Python traceback (Blender's exit code alone does
    not say, docs/BLENDER.md)."""
    command = [BLENDER, "-b", "--factory-startup", "--addons", "morpho", *map(str, args)]
    start = time.perf_counter()
    process = subprocess.run(command, env=blender_environment(), capture_output=True, text=True,
                             timeout=timeout)
    seconds = time.perf_counter() - start
    output = process.stdout + process.stderr
    if process.returncode != 0 or "Traceback" in output or "Error: Morpho" in output:
        raise RuntimeError(f"{' '.join(command)} failed (exit {process.returncode}):\n{output[-3000:]}")
    return seconds, output


def tagged_records(output, tag):
    """The JSON records of lines "@@<tag> {...}" in Blender's output."""
    prefix = f"@@{tag} "
    return [json.loads(line[len(prefix):]) for line in output.splitlines() if line.startswith(prefix)]


def dump_scene(blend, output):
    """Exports `blend` through the add-on (bench/scene_dump.py) into `output` (.npz)."""
    _, text = run_blender([blend, "--python-exit-code", "1", "--python", ROOT / "bench" / "scene_dump.py",
                           "--", output])
    records = tagged_records(text, "dump")
    if not records:
        raise RuntimeError(f"scene_dump wrote no record for {blend}:\n{text[-2000:]}")
    return records[0]


def _seconds(text):
    value, unit = text.split()
    return float(value) / 1000.0 if unit == "ms" else float(value)


def parse_done_line(output):
    """The phases of the add-on's final status line ("Done | Export 12 ms | Build 0 ms | BVH 3 ms |
    Render 1.20 s | 9.5 Mrays/s") as seconds: {"export", "build", "bvh", "render"}."""
    match = None
    for match in _DONE.finditer(output):
        pass
    if match is None:
        raise ValueError("no 'Done | ...' status line in Blender's output")
    phases = {}
    for part in match.group(1).split(" | "):
        name, _, value = part.strip().partition(" ")
        if name in ("Export", "Build", "BVH", "Render"):
            phases[name.lower()] = _seconds(value.strip())
    return phases


def morpho_command_render(blend, out_dir, samples=None):
    """`blender -b <blend> -E MORPHO -o ... -F OPEN_EXR -f 1`, as a render farm runs it:
    (whole-command wall seconds, the Done line's phases). `samples` overrides the file's."""
    out_dir = pathlib.Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    override = ["--python-expr", f"import bpy; bpy.context.scene.morpho.samples = {int(samples)}"] if samples else []
    seconds, output = run_blender([blend, *override, "-E", "MORPHO", "-o", out_dir / "frame_####", "-F", "OPEN_EXR",
                                   "-f", "1"])
    return seconds, parse_done_line(output)


def blender_renders(blend, engine, seeds=(0,), runs=1, save_dir=None, extra=()):
    """Timed F12 renders inside one Blender (bench/blender_render.py): its @@render records."""
    args = [blend, "--python-exit-code", "1", "--python", ROOT / "bench" / "blender_render.py", "--",
            "--engine", engine, "--seeds", *seeds, "--runs", runs, *extra]
    if save_dir is not None:
        pathlib.Path(save_dir).mkdir(parents=True, exist_ok=True)
        args += ["--save-dir", save_dir]
    _, output = run_blender(args)
    return tagged_records(output, "render")
