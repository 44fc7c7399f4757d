"""On a node: one task of a farm job, as the batch script runs it (`morpho-farm task JOBDIR I`,
`morpho-farm merge JOBDIR FRAME`).

A render task runs `blender -b` for one frame or one tile, with its output in the task's log,
and decides from what Blender printed and wrote whether it worked: Blender's exit status alone
does not tell (shared/TOOLCHAIN.md: an exception in a render engine still exits 0). The result
goes to state/<task>.json with a message that names the frame, the tile, the node and the log;
the task's exit status is what Slurm records (non-zero: FAILED, and a merge waiting on it is
cancelled). A finished frame is renamed into place, so an output file is always complete and
`--skip-existing` can trust it; a requeued task (its node died) simply runs again.
"""

import glob
import json
import os
import re
import resource
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import time

from . import merge as merging
from .jobdir import JobDir, read_json

TOOL_DIR = os.path.dirname(os.path.abspath(__file__))
NO_ENGINE_MARKERS = ("Engine 'MORPHO' not available", "engine not found 'MORPHO'")
_RAISED = re.compile(r"^[A-Za-z_.]*(Error|Exception|Exit)\b.*:")
_PHASE = re.compile(r"(Export|Build|BVH|Render) ([0-9.]+) (ms|s)\b")


class TaskFailed(Exception):
    pass


def describe(task):
    """'frame 7' or 'frame 7, tile 1x0 (x 960-1920, y 0-540)'."""
    tile = task.get("tile")
    if tile is None:
        return f"frame {task['frame']}"
    return (f"frame {task['frame']}, tile {tile['column']}x{tile['row']} "
            f"(x {tile['x0']}-{tile['x1']}, y {tile['y0']}-{tile['y1']})")


def writable_directory(directory):
    """None, or why files cannot be created in `directory` (made if missing)."""
    try:
        os.makedirs(directory, exist_ok=True)
        with tempfile.NamedTemporaryFile(dir=directory, prefix=".morpho-farm-write-test-"):
            pass
    except OSError as error:
        return f"{error.strerror or error} ({directory})"
    return None


def phase_seconds(text):
    """The add-on's final status line ("Done | Export 3 ms | Build 2 ms | BVH 1 ms | Render
    18 ms | ...") as {"export": s, "build": s, "bvh": s, "render": s}."""
    done = [line for line in text.splitlines() if "Done | Export" in line]
    if not done:
        return {}
    return {name.lower(): float(value) / (1000.0 if unit == "ms" else 1.0)
            for name, value, unit in _PHASE.findall(done[-1])}


def blender_problem(returncode, text):
    """Why a Blender run failed, from its exit status and output, or None."""
    if any(marker in text for marker in NO_ENGINE_MARKERS):
        return ("Engine 'MORPHO' not available: this node's Blender has no Morpho add-on (install "
                "build/morpho_addon.zip for the workers, or submit with --addon; docs/FARM.md)")
    farm_errors = [line.split("ERROR:", 1)[1].strip() for line in text.splitlines() if "MORPHO-FARM ERROR:" in line]
    if farm_errors:
        return farm_errors[0]
    if returncode is not None and returncode < 0:
        return f"Blender was killed by signal {signal.Signals(-returncode).name} (out of memory, or cancelled?)"
    morpho_errors = [line.split("Error:", 1)[1].strip() for line in text.splitlines()
                     if line.startswith("Error: Morpho:")]
    if morpho_errors:
        return morpho_errors[0]
    if "Traceback (most recent call last)" in text:
        raised = [line.strip() for line in text.splitlines() if _RAISED.match(line)]
        return "a Python error inside Blender" + (f": {raised[-1]}" if raised else "") + " (traceback in the log)"
    if returncode:
        errors = [line.strip() for line in text.splitlines() if line.startswith("Error")]
        return f"Blender exited with status {returncode}" + (f": {errors[-1]}" if errors else "")
    return None


def blender_command(manifest, frame, request_path):
    return [manifest["blender"], "-b", "--factory-startup", "--addons", "morpho", manifest["blend"],
            "--python-exit-code", "1", "--python", os.path.join(TOOL_DIR, "blender_task.py"),
            "-E", "MORPHO", "-f", str(frame), "--", request_path]


def blender_env(manifest):
    env = dict(os.environ)
    if manifest.get("addon_scripts"):
        env["BLENDER_USER_SCRIPTS"] = manifest["addon_scripts"]
    return env


class _Terminate:
    """SIGTERM (scancel, a requeue, the time limit) stops Blender too and is recorded."""

    def __init__(self):
        self.process = None
        self.received = None
        signal.signal(signal.SIGTERM, self)

    def __call__(self, signum, frame):
        self.received = signum
        if self.process is not None and self.process.poll() is None:
            self.process.terminate()


def run_blender(command, env, log_path, header, terminate, started):
    """Runs Blender with its output appended to the log: (exit status, this run's output,
    wall seconds, CPU seconds of Blender). started(pid) is called once it runs."""
    with open(log_path, "a") as log:
        log.write(header + "\n")
        log.flush()
        offset = log.tell()
        if terminate.received:   # stopped before Blender started
            return None, "", 0.0, 0.0
        before = resource.getrusage(resource.RUSAGE_CHILDREN)
        start = time.perf_counter()
        terminate.process = subprocess.Popen(command, stdout=log, stderr=subprocess.STDOUT, env=env,
                                             stdin=subprocess.DEVNULL)
        started(terminate.process.pid)
        returncode = terminate.process.wait()
        wall = time.perf_counter() - start
        after = resource.getrusage(resource.RUSAGE_CHILDREN)
    with open(log_path, errors="replace") as log:
        log.seek(offset)
        text = log.read()
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return returncode, text, wall, cpu


def move_into_place(source, destination):
    os.makedirs(os.path.dirname(destination), exist_ok=True)
    partial = os.path.join(os.path.dirname(destination), f".{os.path.basename(destination)}.partial")
    shutil.move(source, partial)      # a copy when the two are on different filesystems
    os.replace(partial, destination)  # atomic: a reader sees the old file or the whole new one


def remove_stale_outputs(job, name):
    """A previous attempt's files: a run that writes nothing must not pass for one that worked."""
    for path in glob.glob(job.path("render", glob.escape(name) + "_*")):
        rest = os.path.basename(path)[len(name) + 1:]
        if rest[:1].isdigit() or rest[:1] == "-" or rest.startswith("spectral_"):
            os.remove(path)


def run_render(job_root, index):
    job = JobDir(job_root)
    manifest = job.load()
    task = manifest["tasks"][index]
    name, frame = task["name"], task["frame"]
    log_path = job.log_path(name)
    attempt = int(os.environ.get("SLURM_RESTART_COUNT", "0")) + 1
    node = socket.gethostname()
    job.set_state(name, "running", attempt=attempt, started=time.time(), log=log_path,
                  slurm_job=os.environ.get("SLURM_JOB_ID"), message="")
    terminate = _Terminate()
    try:
        if not os.path.isfile(manifest["blend"]):
            raise TaskFailed(f"the .blend {manifest['blend']} is not there on node {node} "
                             "(is the shared filesystem mounted on it?)")
        if shutil.which(manifest["blender"]) is None:
            raise TaskFailed(f"Blender ('{manifest['blender']}') not found on node {node}")
        directories = [job.path("render")] + ([os.path.dirname(task["image"])] if task.get("tile") is None else [])
        for directory in directories:
            problem = writable_directory(directory)
            if problem:
                raise TaskFailed(f"cannot write the output on node {node}: {problem}")
        remove_stale_outputs(job, name)
        request_path = job.path("state", f"{name}.request.json")
        outputs_path = job.path("state", f"{name}.outputs.json")
        if os.path.exists(outputs_path):
            os.remove(outputs_path)
        with open(request_path, "w") as handle:
            json.dump({"frame": frame, "cpus": int(os.environ.get("SLURM_CPUS_PER_TASK", manifest["cpus_per_task"])),
                       "samples": manifest.get("samples"), "format": task["format"],
                       "width": manifest["scene"]["width"], "height": manifest["scene"]["height"],
                       "tile": task.get("tile"), "image_pattern": job.path("render", f"{name}_#"),
                       "spectral_template": job.path("render", f"{name}_spectral_#"),
                       "outputs": outputs_path}, handle)
        header = (f"===== morpho-farm: {describe(task)}, attempt {attempt}, node {node}, "
                  f"{time.strftime('%Y-%m-%d %H:%M:%S')} =====")
        returncode, text, wall, cpu = run_blender(
            blender_command(manifest, frame, request_path), blender_env(manifest), log_path, header, terminate,
            lambda pid: job.set_state(name, "running", blender_pid=pid))
        if terminate.received:
            job.set_state(name, "cancelled", message="stopped by Slurm (cancelled, requeued or out of time)",
                          finished=time.time())
            return 128 + terminate.received
        problem = blender_problem(returncode, text)
        outputs = read_json(outputs_path)
        if problem is None and outputs is None:
            problem = "Blender did not run the farm's task script (see the log)"
        if problem is None and not os.path.isfile(outputs["image"]):
            problem = f"Blender wrote no image (expected {outputs['image']})"
        if problem is None:
            missing = [item["written"] for item in outputs["spectral"] if not os.path.isfile(item["written"])]
            if missing:
                problem = f"the spectral EXR {missing[0]} was not written"
        if problem:
            raise TaskFailed(problem)
        if task.get("tile") is None:
            move_into_place(outputs["image"], task["image"])
            for item in outputs["spectral"]:
                move_into_place(item["written"], item["final"])
        warnings = [line.split("Warning:", 1)[1].strip() for line in text.splitlines()
                    if line.startswith("Warning: Morpho:")]
        job.set_state(name, "done", finished=time.time(), seconds=wall, cpu_seconds=cpu,
                      phases=phase_seconds(text), outputs=outputs, warnings=warnings, message="")
        return 0
    except (TaskFailed, OSError) as failure:
        message = f"{describe(task)}: {failure} (node {node}, log {log_path})"
        job.set_state(name, "failed", finished=time.time(), message=message)
        print(f"morpho-farm: FAILED {message}", file=sys.stderr)
        return 1


def run_merge(job_root, frame):
    """Assembles a split frame from its tiles once all of them are done (the dependency makes
    Slurm start it only then): the image with every pass, and each spectral EXR."""
    job = JobDir(job_root)
    manifest = job.load()
    merge = manifest["merges"][str(frame)]
    name = merge["name"]
    log_path = job.log_path(name)
    job.set_state(name, "running", started=time.time(), log=log_path, message="",
                  attempt=int(os.environ.get("SLURM_RESTART_COUNT", "0")) + 1)
    start = time.perf_counter()
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    tiles = [manifest["tasks"][index] for index in merge["tasks"]]
    try:
        states = [job.state(tile["name"]) for tile in tiles]
        unfinished = [describe(tile) for tile, state in zip(tiles, states) if state.get("state") != "done"]
        if unfinished:
            raise TaskFailed("tiles not rendered: " + "; ".join(unfinished))
        width, height = manifest["scene"]["width"], manifest["scene"]["height"]
        with open(log_path, "a") as log:
            log.write(f"===== morpho-farm: merging frame {frame} on {socket.gethostname()} =====\n")
            pieces = [(tile["tile"], state["outputs"]["image"], False) for tile, state in zip(tiles, states)]
            merging.assemble(merge["image"], pieces, width, height, log)
            finals = {}
            for tile, state in zip(tiles, states):
                for item in state["outputs"]["spectral"]:
                    finals.setdefault(item["final"], []).append((tile["tile"], item["written"], True))
            for final, parts in finals.items():
                if len(parts) != len(tiles):
                    raise TaskFailed(f"not every tile wrote the spectral EXR {final}")
                merging.assemble(final, parts, width, height, log)
        if not manifest.get("keep_tiles"):
            for tile, state in zip(tiles, states):
                for path in [state["outputs"]["image"]] + [item["written"] for item in state["outputs"]["spectral"]]:
                    if os.path.exists(path):
                        os.remove(path)
        after = resource.getrusage(resource.RUSAGE_CHILDREN)
        job.set_state(name, "done", finished=time.time(), seconds=time.perf_counter() - start,
                      cpu_seconds=(after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime),
                      outputs={"image": merge["image"], "spectral": sorted(finals)}, message="")
        return 0
    except (TaskFailed, merging.MergeError, OSError) as failure:
        message = f"frame {frame}, merging its tiles: {failure} (node {socket.gethostname()}, log {log_path})"
        job.set_state(name, "failed", finished=time.time(), message=message)
        print(f"morpho-farm: FAILED {message}", file=sys.stderr)
        return 1
