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

import os
import resource
import sys
import time

from . import plain_json
from .jobdir import JobDir, create_unique, hostname, read_json

# A task imports neither json, re, glob nor signal.py: they import enum, functools and collections
# and compile regular expressions in pure Python, ~0.012 CPU s and ~300 page faults of every task
# process on the VM of docs/FARM.md, i.e. of every tile (plain_json.py). _signal is signal.py's C
# core: the same signal() and constants, without its enums.
try:
    import _signal as signal
except ImportError:
    import signal

TOOL_DIR = os.path.dirname(os.path.abspath(__file__))
NO_ENGINE_MARKERS = ("Engine 'MORPHO' not available", "engine not found 'MORPHO'")
_RAISED = r"^[A-Za-z_.]*(Error|Exception|Exit)\b.*:"    # a traceback's last line (re only on failure)
_PHASES = ("Export", "Build", "BVH", "Render")


class TaskFailed(Exception):
    pass


def describe(task):
    """'frame 7', 'frame 7, exporting its scene for its tiles' or 'frame 7, tile 1x0 (x 960-1920,
    y 0-540)'."""
    tile = task.get("tile")
    if task.get("kind") == "export":
        return f"frame {task['frame']}, exporting its scene for its tiles"
    if tile is None:
        return f"frame {task['frame']}"
    return (f"frame {task['frame']}, tile {tile['column']}x{tile['row']} "
            f"(x {tile['x0']}-{tile['x1']}, y {tile['y0']}-{tile['y1']})")


def writable_directory(directory):
    """None, or why files cannot be created in `directory` (made if missing)."""
    try:
        os.makedirs(directory, exist_ok=True)
        descriptor, path = create_unique(directory, ".morpho-farm-write-test-")
        os.close(descriptor)
        os.remove(path)
    except OSError as error:
        return f"{error.strerror or error} ({directory})"
    return None


def phase_seconds(text):
    """The add-on's final status line ("Done | Export 3 ms | Build 2 ms | BVH 1 ms | Render
    18 ms | ...") as {"export": s, "build": s, "bvh": s, "render": s}."""
    done = [line for line in text.splitlines() if "Done | Export" in line]
    phases = {}
    for field in done[-1].split("|") if done else ():
        words = field.split()     # "Render 8.06 s"
        if len(words) == 3 and words[0] in _PHASES and words[2] in ("ms", "s"):
            try:
                phases[words[0].lower()] = float(words[1]) / (1000.0 if words[2] == "ms" else 1.0)
            except ValueError:
                continue
    return phases


def blender_problem(returncode, text, program="Blender"):
    """Why a Blender run (or a tile's Python, `program`) failed, from its exit status and
    output, or None."""
    if any(marker in text for marker in NO_ENGINE_MARKERS):
        return ("Engine 'MORPHO' not available: this node's Blender has no Morpho add-on (install "
                "build/morpho_addon.zip for the workers, or submit with --addon; docs/FARM.md)")
    farm_errors = [line.split("ERROR:", 1)[1].strip() for line in text.splitlines() if "MORPHO-FARM ERROR:" in line]
    if farm_errors:
        return farm_errors[0]
    if returncode is not None and returncode < 0:
        from signal import Signals
        return f"{program} was killed by signal {Signals(-returncode).name} (out of memory, or cancelled?)"
    morpho_errors = [line.split("Error:", 1)[1].strip() for line in text.splitlines()
                     if line.startswith("Error: Morpho:")]
    if morpho_errors:
        return morpho_errors[0]
    if "Traceback (most recent call last)" in text:
        import re
        raised = [line.strip() for line in text.splitlines() if re.match(_RAISED, line)]
        where = "inside Blender" if program == "Blender" else f"in {program}"
        return f"a Python error {where}" + (f": {raised[-1]}" if raised else "") + " (traceback in the log)"
    if returncode:
        errors = [line.strip() for line in text.splitlines() if line.startswith("Error")]
        return f"{program} exited with status {returncode}" + (f": {errors[-1]}" if errors else "")
    return None


def blender_command(manifest, frame, request_path, render=True):
    """The Blender of a frame or a merge (render: Morpho's engine renders frame `frame`), or of
    an export (the task script renders the frame itself, writing nothing)."""
    command = [manifest["blender"], "-b", "--factory-startup", "--addons", "morpho", manifest["blend"],
               "--python-exit-code", "1", "--python", os.path.join(TOOL_DIR, "blender_task.py")]
    return command + (["-E", "MORPHO", "-f", str(frame)] if render else []) + ["--", request_path]


def tile_command(manifest, request_path):
    """The tile's process: the tile's Python running tile_render.py or, when that Python is
    the one running this task, tile_render.main in a forked child of this process (a callable
    for run_logged): the same code and output without a second interpreter's start (~0.05 CPU
    s per tile)."""
    if same_interpreter(manifest["python"]):
        from . import tile_render
        return lambda: tile_render.main(request_path)
    return [manifest["python"], os.path.join(TOOL_DIR, "tile_render.py"), request_path]


def merge_command(manifest, request_path):
    """The merge's process, as tile_command's: merge_render.py, or its main in a forked child of
    this process when the merge's Python is this one (no second interpreter's start)."""
    if same_interpreter(manifest["python"]):
        def merge():
            sys.path.insert(0, TOOL_DIR)     # merge_render's own imports (exr, stamp, tile_render)
            import merge_render
            merge_render.main(request_path)
        return merge
    return [manifest["python"], os.path.join(TOOL_DIR, "merge_render.py"), request_path]


def same_interpreter(python):
    """Whether the command `python` is the interpreter running this process."""
    if os.path.isabs(python):    # submit records its own sys.executable: no PATH search
        path = python if os.access(python, os.X_OK) else None
    else:
        import shutil
        path = shutil.which(python)
    try:
        return path is not None and os.path.samefile(path, sys.executable)
    except OSError:
        return False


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


class _Forked:
    """`target()` run in a forked child of this process with its output in `log`, as
    subprocess.Popen runs a command: pid, poll, wait (the exit status; -N: killed by signal N),
    terminate. The child exits as a Python would: SystemExit's code, 1 and the traceback on an
    exception."""

    def __init__(self, target, log):
        sys.stdout.flush()
        sys.stderr.flush()
        self.returncode = None
        self.pid = os.fork()
        if self.pid == 0:
            self._child(target, log)

    @staticmethod
    def _child(target, log):
        code = 1
        try:
            signal.signal(signal.SIGTERM, signal.SIG_DFL)
            stdin = os.open(os.devnull, os.O_RDONLY)
            os.dup2(stdin, 0)
            os.dup2(log.fileno(), 1)
            os.dup2(log.fileno(), 2)
            # Python's own streams onto the log (whatever sys.stdout was: a test's capture, ...)
            sys.stdout = open(1, "w", buffering=1, closefd=False)
            sys.stderr = open(2, "w", buffering=1, closefd=False)
            try:
                target()
                code = 0
            except SystemExit as exit:
                if exit.code is None or isinstance(exit.code, int):
                    code = exit.code or 0
                else:
                    print(exit.code, file=sys.stderr)
            except BaseException:  # as an interpreter reports an uncaught exception
                import traceback
                traceback.print_exc()
        finally:
            try:
                sys.stdout.flush()
                sys.stderr.flush()
            finally:
                os._exit(code)

    def poll(self):
        if self.returncode is None:
            pid, status = os.waitpid(self.pid, os.WNOHANG)
            if pid:
                self.returncode = os.waitstatus_to_exitcode(status)
        return self.returncode

    def wait(self):
        if self.returncode is None:
            try:
                _, status = os.waitpid(self.pid, 0)    # retried after a signal handler (PEP 475)
                self.returncode = os.waitstatus_to_exitcode(status)
            except ChildProcessError:    # reaped meanwhile by poll() in _Terminate's handler
                if self.returncode is None:
                    raise
        return self.returncode

    def terminate(self):
        if self.returncode is None:
            os.kill(self.pid, signal.SIGTERM)


def run_logged(command, env, log_path, header, terminate, started):
    """Runs Blender (or a tile's Python) with its output appended to the log: (exit status, this
    run's output, wall seconds, CPU seconds of the process). `command`: a command line, or a
    callable run in a forked child (_Forked; `env` is then this process's). started(pid) is
    called once it runs."""
    with open(log_path, "a") as log:
        log.write(header + "\n")
        log.flush()
        offset = log.tell()
        if terminate.received:   # stopped before Blender started
            return None, "", 0.0, 0.0
        before = resource.getrusage(resource.RUSAGE_CHILDREN)
        start = time.perf_counter()
        if callable(command):
            terminate.process = _Forked(command, log)
        else:
            import subprocess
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
    import shutil
    os.makedirs(os.path.dirname(destination), exist_ok=True)
    partial = os.path.join(os.path.dirname(destination), f".{os.path.basename(destination)}.partial")
    shutil.move(source, partial)      # a copy when the two are on different filesystems
    os.replace(partial, destination)  # atomic: a reader sees the old file or the whole new one


def visible_entries(directory):
    """What glob.glob(directory/*) names, as names (no glob import, see the imports above): the
    entries not starting with ".", none when the directory is missing."""
    try:
        return [entry for entry in os.listdir(directory) if not entry.startswith(".")]
    except FileNotFoundError:
        return []


def remove_stale_outputs(job, name):
    """A previous attempt's files: a run that writes nothing must not pass for one that worked."""
    for entry in visible_entries(job.path("render")):
        rest = entry[len(name) + 1:] if entry.startswith(name + "_") else None
        if rest is not None and (rest[:1].isdigit() or rest[:1] == "-" or rest.startswith("spectral_")):
            os.remove(job.path("render", entry))


class _Run:
    """One task's bookkeeping: its record, log and the process it runs."""

    def __init__(self, job, manifest, name, what):
        self.job, self.name, self.what = job, name, what
        self.log_path = job.log_path(name)
        self.node = hostname()
        self.attempt = int(os.environ.get("SLURM_RESTART_COUNT", "0")) + 1
        self.cpus = int(os.environ.get("SLURM_CPUS_PER_TASK", manifest["cpus_per_task"]))
        job.set_state(name, "running", attempt=self.attempt, started=time.time(), log=self.log_path,
                      slurm_job=os.environ.get("SLURM_JOB_ID"), message="")
        self.terminate = _Terminate()
        self.wall = self.cpu = 0.0

    def paths(self):
        """(request, outputs) files of the task, the outputs of an earlier attempt removed."""
        request = self.job.path("state", f"{self.name}.request.json")
        outputs = self.job.path("state", f"{self.name}.outputs.json")
        if os.path.exists(outputs):
            os.remove(outputs)
        return request, outputs

    def run(self, command, env, program="Blender"):
        """Runs the task's process; its problem (TaskFailed) or the output it printed."""
        header = (f"===== morpho-farm: {self.what}, attempt {self.attempt}, node {self.node}, "
                  f"{time.strftime('%Y-%m-%d %H:%M:%S')} =====")
        returncode, text, wall, cpu = run_logged(
            command, env, self.log_path, header, self.terminate,
            lambda pid: self.job.set_state(self.name, "running", pid=pid))
        self.wall += wall
        self.cpu += cpu
        if self.terminate.received:
            raise _Stopped()
        problem = blender_problem(returncode, text, program)
        if problem:
            raise TaskFailed(problem)
        return text

    def done(self, text, **fields):
        warnings = [line.split("Warning:", 1)[1].strip() for line in text.splitlines()
                    if line.startswith("Warning: Morpho:")]
        own = resource.getrusage(resource.RUSAGE_SELF)   # this morpho-farm process: a task's cost too
        own_cpu = own.ru_utime + own.ru_stime
        self.job.set_state(self.name, "done", finished=time.time(), seconds=self.wall, cpu_seconds=self.cpu + own_cpu,
                           task_cpu_seconds=own_cpu, phases=phase_seconds(text), warnings=warnings, message="", **fields)
        return 0

    def stopped(self):
        self.job.set_state(self.name, "cancelled", message="stopped by Slurm (cancelled, requeued or out of time)",
                           finished=time.time())
        return 128 + self.terminate.received

    def failed(self, failure):
        message = f"{self.what}: {failure} (node {self.node}, log {self.log_path})"
        self.job.set_state(self.name, "failed", finished=time.time(), message=message)
        print(f"morpho-farm: FAILED {message}", file=sys.stderr)
        return 1


class _Stopped(Exception):
    pass


def blender_request(manifest, task, run, **extra):
    """What blender_task.py needs for a frame, an export or a merge of `task`'s frame."""
    return dict({"frame": task["frame"], "cpus": run.cpus, "samples": manifest.get("samples"),
                 "format": manifest["format"], "width": manifest["scene"]["width"],
                 "height": manifest["scene"]["height"], "image_pattern": run.job.path("render", f"{run.name}_#"),
                 "spectral_template": run.job.path("render", f"{run.name}_spectral_#")}, **extra)


def check_blender_node(manifest, node):
    import shutil
    if not os.path.isfile(manifest["blend"]):
        raise TaskFailed(f"the .blend {manifest['blend']} is not there on node {node} "
                         "(is the shared filesystem mounted on it?)")
    if shutil.which(manifest["blender"]) is None:
        raise TaskFailed(f"Blender ('{manifest['blender']}') not found on node {node}")


def check_writable(directories, node):
    for directory in directories:
        problem = writable_directory(directory)
        if problem:
            raise TaskFailed(f"cannot write the output on node {node}: {problem}")


def write_request(path, request):
    with open(path, "w") as handle:
        plain_json.dump(request, handle)


def render_frame(job, manifest, task, run):
    """A whole frame in Blender, renamed into place once complete."""
    check_blender_node(manifest, run.node)
    check_writable([job.path("render"), os.path.dirname(task["image"])], run.node)
    remove_stale_outputs(job, run.name)
    request_path, outputs_path = run.paths()
    write_request(request_path, blender_request(manifest, task, run, mode="frame", outputs=outputs_path))
    text = run.run(blender_command(manifest, task["frame"], request_path), blender_env(manifest))
    outputs = delivered_outputs(outputs_path)
    move_into_place(outputs["image"], task["image"])
    for item in outputs["spectral"]:
        move_into_place(item["written"], item["final"])
    return run.done(text, outputs=outputs)


def delivered_outputs(outputs_path):
    """The files a Blender task said it would write, checked."""
    outputs = read_json(outputs_path)
    if outputs is None:
        raise TaskFailed("Blender did not run the farm's task script (see the log)")
    if outputs.get("image") and not os.path.isfile(outputs["image"]):
        raise TaskFailed(f"Blender wrote no image (expected {outputs['image']})")
    missing = [item["written"] for item in outputs["spectral"] if not os.path.isfile(item["written"])]
    if missing:
        raise TaskFailed(f"the spectral EXR {missing[0]} was not written")
    return outputs


def export_frame(job, manifest, task, run):
    """A split frame's scene, exported once in Blender for its tiles (blender_task.py)."""
    check_blender_node(manifest, run.node)
    export_dir = job.path("export", run.name)
    check_writable([export_dir], run.node)
    for stale in visible_entries(export_dir):
        os.remove(os.path.join(export_dir, stale))
    request_path, outputs_path = run.paths()
    write_request(request_path, blender_request(manifest, task, run, mode="export", outputs=outputs_path,
                                                export_dir=export_dir))
    text = run.run(blender_command(manifest, task["frame"], request_path, render=False), blender_env(manifest))
    outputs = read_json(outputs_path)
    if outputs is None:
        raise TaskFailed("Blender did not run the farm's task script (see the log)")
    missing = [layer["file"] for layer in outputs["layers"] if not os.path.isfile(layer["file"])]
    if missing:
        raise TaskFailed(f"the export {missing[0]} was not written")
    return run.done(text, outputs=outputs)


def render_tile(job, manifest, task, run):
    """One tile with plain Python and morpho_core, from its frame's export (tile_render.py)."""
    export = job.state(task["export"])
    if export.get("state") != "done":
        raise TaskFailed(f"the frame's export ({task['export']}) has not finished: {export.get('state', 'no record')}")
    check_writable([job.path("render")], run.node)
    remove_stale_outputs(job, run.name)
    exported = export["outputs"]
    spectral = {item["layer"]: item for item in exported["spectral"]}
    layers, files = [], {}
    for number, layer in enumerate(exported["layers"]):
        item = spectral.get(layer["layer"])
        layers.append({"layer": layer["layer"], "file": layer["file"],
                       "spectral": None if item is None else {
                           "template": job.path("render", f"{run.name}_spectral_#"), "suffix": item["suffix"],
                           "final": item["final"]}})
        files[layer["layer"]] = job.path("render", f"{run.name}_{number}.tile")
    request_path, outputs_path = run.paths()
    write_request(request_path, {"name": run.name, "frame": task["frame"], "cpus": run.cpus, "tile": task["tile"], "layers": layers,
                                 "addon": exported["addon"], "tile_files": files, "outputs": outputs_path})
    text = run.run(tile_command(manifest, request_path), dict(os.environ), program="the tile's Python")
    outputs = read_json(outputs_path)
    if outputs is None:
        raise TaskFailed("the tile's Python wrote no result (see the log)")
    missing = [path for path in list(outputs["tile_files"].values()) + [item["written"] for item in outputs["spectral"]]
               if not os.path.isfile(path)]
    if missing:
        raise TaskFailed(f"the tile's file {missing[0]} was not written")
    return run.done(text, outputs=outputs)


def run_render(job_root, index):
    """Task `index` of the job: a frame, a split frame's export or one of its tiles."""
    job = JobDir(job_root)
    manifest = job.load()
    task = manifest["tasks"][index]
    run = _Run(job, manifest, task["name"], describe(task))
    kind = task.get("kind", "frame")
    try:
        return {"frame": render_frame, "export": export_frame, "tile": render_tile}[kind](job, manifest, task, run)
    except _Stopped:
        return run.stopped()
    except (TaskFailed, OSError) as failure:
        return run.failed(failure)


def merge_in_blender(job, manifest, merge, run, tiles, states, frame):
    """Blender writes the image from the tiles' passes (blender_task.py "merge"), as the frame
    task writes a whole frame: (its output, the image written)."""
    check_blender_node(manifest, run.node)
    request_path, outputs_path = run.paths()
    write_request(request_path, blender_request(
        manifest, merge, run, mode="merge", outputs=outputs_path,
        tiles=[{"name": tile["name"], "files": state["outputs"]["tile_files"]} for tile, state in zip(tiles, states)]))
    text = run.run(blender_command(manifest, frame, request_path), blender_env(manifest))
    outputs = read_json(outputs_path)
    if outputs is None or not os.path.isfile(outputs["image"]):
        raise TaskFailed("Blender wrote no merged image (see the log)")
    return text, outputs["image"]


def merge_in_python(job, manifest, merge, run, tiles, states, exported):
    """Plain Python writes the multilayer EXR from the tiles' passes with the header Blender
    would write (merge_render.py), without Blender's start and load: (its output, the image)."""
    plan = exported["merge"]
    image = job.path("render", f"{run.name}{plan['extension']}")
    request_path, outputs_path = run.paths()
    layers = [{"layer": layer["layer"], "passes": layer["passes"],
               "tiles": [state["outputs"]["tile_files"][layer["layer"]] for state in states]}
              for layer in exported["layers"]]
    write_request(request_path, {
        "name": run.name, "width": manifest["scene"]["width"], "height": manifest["scene"]["height"],
        "image": image, "addon": exported["addon"], "layers": layers, "stamp": plan["stamp"],
        "stamp_dynamic": plan["stamp_dynamic"], "outputs": outputs_path,
        "render_seconds": sum(state.get("seconds", 0.0) for state in states)})
    text = run.run(merge_command(manifest, request_path), dict(os.environ), program="the merge's Python")
    if read_json(outputs_path) is None or not os.path.isfile(image):
        raise TaskFailed("the merge's Python wrote no image (see the log)")
    return text, image


def run_merge(job_root, frame):
    """Assembles a split frame once all its tiles are done (the dependency makes Slurm start it
    only then): plain Python writes a multilayer EXR (merge_in_python), Blender any frame only
    Blender can write (merge_in_blender), and oiiotool pastes each spectral EXR."""
    import shutil

    from . import merge as merging
    job = JobDir(job_root)
    manifest = job.load()
    merge = manifest["merges"][str(frame)]
    run = _Run(job, manifest, merge["name"], f"frame {frame}, merging its tiles")
    tiles = [manifest["tasks"][index] for index in merge["tasks"]]
    try:
        states = [job.state(tile["name"]) for tile in tiles]
        unfinished = [describe(tile) for tile, state in zip(tiles, states) if state.get("state") != "done"]
        if unfinished:
            raise TaskFailed("tiles not rendered: " + "; ".join(unfinished))
        check_writable([job.path("render"), os.path.dirname(merge["image"])], run.node)
        remove_stale_outputs(job, run.name)
        exported = job.state(merge["export"]).get("outputs", {})
        plan = exported.get("merge")
        if plan is not None and not plan["blockers"]:
            text, image = merge_in_python(job, manifest, merge, run, tiles, states, exported)
        else:
            text, image = merge_in_blender(job, manifest, merge, run, tiles, states, frame)
        before = resource.getrusage(resource.RUSAGE_CHILDREN)
        finals = {}
        for tile, state in zip(tiles, states):
            for item in state["outputs"]["spectral"]:
                finals.setdefault(item["final"], []).append((tile["tile"], item["written"]))
        width, height = manifest["scene"]["width"], manifest["scene"]["height"]
        with open(run.log_path, "a") as log:
            for final, parts in finals.items():
                if len(parts) != len(tiles):
                    raise TaskFailed(f"not every tile wrote the spectral EXR {final}")
                merging.assemble(final, parts, width, height, log)
        after = resource.getrusage(resource.RUSAGE_CHILDREN)
        run.cpu += (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
        move_into_place(image, merge["image"])
        if not manifest.get("keep_tiles"):
            for state in states:
                for path in list(state["outputs"]["tile_files"].values()) + [item["written"] for item in
                                                                              state["outputs"]["spectral"]]:
                    if os.path.exists(path):
                        os.remove(path)
            shutil.rmtree(job.path("export", merge["export"]), ignore_errors=True)
        return run.done(text, outputs={"image": merge["image"], "spectral": sorted(finals)})
    except _Stopped:
        return run.stopped()
    except (TaskFailed, merging.MergeError, OSError) as failure:
        return run.failed(failure)
