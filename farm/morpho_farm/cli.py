"""morpho-farm: Morpho renders on a Slurm cluster (docs/FARM.md).

    morpho-farm submit --blend F --frames A-B|N --output PATTERN [--tiles CxR] [--samples N]
                       [--partition P] [--wait] [--skip-existing] ...
    morpho-farm status JOB        (JOB: the job directory submit printed, or a Slurm job id)
    morpho-farm cancel JOB

submit writes a job directory and an sbatch script per job array: one task per frame, or with
--tiles one task per tile of each frame plus, per frame, a merge task that starts when that
frame's tiles are all done (--dependency=afterok) and assembles the frame. Frames are written
whole, through a rename, so --skip-existing on a re-submit renders exactly the missing ones.
The internal commands `task` and `merge` are what the batch scripts run on the nodes.
"""

import argparse
import json
import os
import shlex
import shutil
import subprocess
import sys
import tempfile
import time
import zipfile

from . import slurm, spec
from . import status as job_status
from .jobdir import JobDir, read_json
from .task import writable_directory

FARM_DIR = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))   # farm/: copied into each job
EXR_FORMATS = ("OPEN_EXR_MULTILAYER", "OPEN_EXR")
FORMATS = EXR_FORMATS + ("PNG", "TIFF", "JPEG")
PROBE_TIMEOUT_S = 300


class FarmError(RuntimeError):
    pass


# ----------------------------------------------------------------------------- submit


def absolute_pattern(pattern):
    """The output pattern with a relative path made absolute here (the nodes' working
    directory is not ours); '//' (the .blend's folder) is Blender's to resolve. A trailing '/'
    (frames named by number only) is kept."""
    if pattern.startswith("//"):
        return pattern
    absolute = os.path.abspath(pattern)
    return absolute + os.sep if pattern.endswith(("/", os.sep)) else absolute


def output_directory(pattern, blend):
    directory = os.path.dirname(pattern[2:] if pattern.startswith("//") else pattern)
    return os.path.join(os.path.dirname(blend), directory) if pattern.startswith("//") else directory


def probe_scene(args, blend, pattern, frames):
    """Runs Blender once here to read the scene (no add-on needed)."""
    with tempfile.TemporaryDirectory(prefix="morpho-farm-probe-") as scratch:
        request, result = os.path.join(scratch, "request.json"), os.path.join(scratch, "result.json")
        with open(request, "w") as handle:
            json.dump({"output": pattern, "format": args.format, "frames": frames}, handle)
        command = [args.blender, "-b", "--factory-startup", blend, "--python-exit-code", "1",
                   "--python", os.path.join(FARM_DIR, "morpho_farm", "blender_probe.py"), "--", request, result]
        try:
            completed = subprocess.run(command, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                                       timeout=PROBE_TIMEOUT_S, stdin=subprocess.DEVNULL)
        except FileNotFoundError:
            raise FarmError(f"Blender ('{args.blender}') not found here: install it or pass --blender")
        info = read_json(result)
        if info is None:
            raise FarmError(f"Blender could not read {blend} (exit {completed.returncode}):\n"
                            + completed.stdout.strip()[-1500:])
        return info


def check_tile_python(python):
    """The tiles run `python` with numpy and the add-on's morpho_core (built for Blender's
    Python): refuse a Python here that cannot even import numpy (e.g. a pyenv python3 on PATH),
    before anything is submitted."""
    try:
        found = subprocess.run([python, "-c", "import sys, numpy; print(sys.version_info[:2])"],
                               capture_output=True, text=True, timeout=60, stdin=subprocess.DEVNULL)
    except (OSError, subprocess.TimeoutExpired) as error:
        raise FarmError(f"--python {python}: cannot run it ({error})")
    if found.returncode != 0:
        raise FarmError(f"--python {python} has no numpy: a split frame's tiles run that Python with numpy and "
                        "morpho_core (Debian: --python /usr/bin/python3)")


def addon_scripts(addon, job):
    """BLENDER_USER_SCRIPTS for the workers: a zip (build/morpho_addon.zip) is unpacked into the
    job directory, on the shared filesystem; a directory must hold addons/morpho."""
    if addon is None:
        return None
    addon = os.path.abspath(addon)
    if os.path.isfile(addon) and zipfile.is_zipfile(addon):
        target = job.path("addon", "addons")
        with zipfile.ZipFile(addon) as archive:
            if not any(name.startswith("morpho/") for name in archive.namelist()):
                raise FarmError(f"{addon} is not the Morpho add-on (no morpho/ inside)")
            archive.extractall(target)
        compile_python(target)
        return job.path("addon")
    if os.path.isfile(os.path.join(addon, "addons", "morpho", "__init__.py")):
        return addon
    raise FarmError(f"--addon {addon}: give build/morpho_addon.zip or a scripts directory with addons/morpho "
                    "(like build/addon)")


def compile_python(directory):
    """Byte-compiles the job's own copy of Python code (morpho_farm, an unpacked add-on) once, at
    submit, for this interpreter (the tasks' by default): every task imports it, and where
    Python writes no bytecode (PYTHONDONTWRITEBYTECODE, as on this machine, or a share the
    nodes cannot write) each task would compile it again: ~25 ms of CPU per tile task
    (docs/FARM.md). Timestamp-checked, as Python's own cache: an edited file is compiled again."""
    import compileall
    import py_compile

    compileall.compile_dir(directory, quiet=2, invalidation_mode=py_compile.PycInvalidationMode.TIMESTAMP)


def copy_tool(job):
    target = job.path("tool")
    if os.path.exists(target):
        shutil.rmtree(target)
    os.makedirs(target)
    shutil.copy2(os.path.join(FARM_DIR, "morpho-farm"), target)
    shutil.copytree(os.path.join(FARM_DIR, "morpho_farm"), os.path.join(target, "morpho_farm"),
                    ignore=shutil.ignore_patterns("__pycache__", "*.pyc"))
    compile_python(os.path.join(target, "morpho_farm"))


def plan_tasks(frames, info, tiles, args):
    """(tasks, merges, blocks): one task per frame; or, with tiles, per frame an export task (its
    scene, once, in Blender), a task per tile (plain Python, after the export) and a merge (after
    the tiles). blocks: runs of consecutive tasks submitted as one job array each, with the
    tasks they wait for (the frame's export, for its tiles)."""
    tasks, merges, blocks = [], {}, []
    if tiles is None:
        for frame in frames:
            tasks.append({"kind": "frame", "name": spec.tile_name(frame), "frame": frame, "tile": None,
                          "image": info["images"][str(frame)], "format": args.format})
        blocks.append({"first": 0, "count": len(tasks), "after": []})
    else:
        for frame in frames:
            tasks.append({"kind": "export", "name": f"{spec.tile_name(frame)}_export", "frame": frame, "tile": None,
                          "image": info["images"][str(frame)]})
        blocks.append({"first": 0, "count": len(frames), "after": []})
        for export, frame in enumerate(frames):
            image = info["images"][str(frame)]
            first = len(tasks)
            for rect in spec.tile_rects(info["width"], info["height"], *tiles):
                tasks.append({"kind": "tile", "name": spec.tile_name(frame, rect), "frame": frame, "tile": rect,
                              "image": image, "export": tasks[export]["name"]})
            blocks.append({"first": first, "count": len(tasks) - first, "after": [export]})
            merges[str(frame)] = {"name": f"{spec.tile_name(frame)}_merge", "frame": frame,
                                  "tasks": list(range(first, len(tasks))), "export": tasks[export]["name"],
                                  "image": image}
    for index, task in enumerate(tasks):
        task["index"] = index
    return tasks, merges, blocks


def sbatch_header(manifest, job, job_name, output, extra):
    lines = ["#!/bin/sh", f"#SBATCH --job-name={job_name}", f"#SBATCH --output={output}",
             "#SBATCH --open-mode=append",
             "#SBATCH --requeue"]    # a task whose node dies runs again elsewhere
    if manifest.get("partition"):
        lines.append(f"#SBATCH --partition={manifest['partition']}")
    if manifest.get("mem"):
        lines.append(f"#SBATCH --mem={manifest['mem']}")
    if manifest.get("time"):
        lines.append(f"#SBATCH --time={manifest['time']}")
    lines += [f"#SBATCH {line}" for line in extra]
    lines += [f"#SBATCH {option}" for option in manifest.get("sbatch_args", [])]
    return lines


def tool_command(manifest, job, *args):
    """A node's `morpho-farm task|merge` command line. `-S`: the task's Python starts without
    site (~0.015 CPU s of every task) and adds it when an import needs it
    (morpho_farm/site_on_demand.py)."""
    return " ".join(shlex.quote(part) for part in
                    [manifest["python"], "-S", job.path("tool", "morpho-farm"), *args])


# A tile's process (plain Python and morpho_core, no Blender) asks glibc's malloc for transparent
# huge pages: `hugetlb=1` advises them (madvise MADV_HUGEPAGE) for what malloc maps, and
# `mmap_threshold` (glibc's largest, 32 MiB) keeps the blocks of Embree's BVH build (its primitive
# references and nodes, ~7 MB for fig1) and the tile's films in that heap instead of one mapping
# each. Every 4 KiB page first touched is a page fault, ~11 µs of CPU on the VM of docs/FARM.md;
# with huge pages a 2 MiB page is one. A 4K corner tile task at 1 spp: 5,120 -> 3,716 page faults,
# 0.166 -> 0.151 CPU s (session 12, medians of 10 interleaved). Memory placement only: the
# same BVH, the same pixels. A glibc without these tunables (< 2.35) ignores them; the node's
# own GLIBC_TUNABLES come first.
TILE_MALLOC_TUNABLES = "glibc.malloc.hugetlb=1:glibc.malloc.mmap_threshold=33554432"


def tile_environment(tasks):
    """The shell assignment in front of a job array's command line: the tiles' malloc settings
    when every task of the array is a tile (no Blender inherits them), else nothing."""
    if not tasks or any(task.get("kind") != "tile" for task in tasks):
        return ""
    return f'GLIBC_TUNABLES="${{GLIBC_TUNABLES:+$GLIBC_TUNABLES:}}{TILE_MALLOC_TUNABLES}" '


def write_array_script(manifest, job, number, offset, count):
    """One job array: task k of it is the job's task offset + k."""
    throttle = f"%{manifest['max_parallel']}" if manifest.get("max_parallel") else ""
    lines = sbatch_header(manifest, job, f"morpho-{manifest['stem']}", job.path("logs", "slurm", "render-%A_%a.out"),
                          [f"--array=0-{count - 1}{throttle}", f"--cpus-per-task={manifest['cpus_per_task']}"])
    lines += ["# Renders one frame in Blender, exports a split frame's scene in Blender, or renders one of",
              "# its tiles in plain Python (morpho_farm/task.py); the task's own log is",
              f"# {job.path('logs')}/<task>.log and its result state/<task>.json.",
              tile_environment(manifest["tasks"][offset:offset + count]) + "exec " +
              tool_command(manifest, job, "task", job.root) + f' $((SLURM_ARRAY_TASK_ID + {offset}))']
    path = job.path(f"render_{number}.sbatch")
    with open(path, "w") as handle:
        handle.write("\n".join(lines) + "\n")
    return path


def write_merge_script(manifest, job):
    lines = sbatch_header(manifest, job, f"morpho-{manifest['stem']}-merge",
                          job.path("logs", "slurm", "merge-%j.out"), ["--cpus-per-task=1"])
    lines += ["# Assembles frame $1 from its tiles: Blender writes the image from their passes, oiiotool",
              "# pastes the spectral EXRs (morpho_farm/task.py run_merge); submitted once per frame with",
              "# --dependency=afterok on that frame's tile tasks.",
              "exec " + tool_command(manifest, job, "merge", job.root) + ' "$1"']
    path = job.path("merge.sbatch")
    with open(path, "w") as handle:
        handle.write("\n".join(lines) + "\n")
    return path


def array_chunks(count, limit):
    """(script number, first task, tasks) of each job array: at most `limit` tasks per array,
    the cluster's MaxArraySize (array indices run 0 .. MaxArraySize - 1)."""
    return [(number, offset, min(limit, count - offset)) for number, offset in enumerate(range(0, count, limit))]


def write_scripts(manifest, job, limit):
    """[(script, first task, tasks, tasks waited for)] of every job array (each block of tasks
    cut at the cluster's MaxArraySize), and the merge script."""
    chunks, number = [], 0
    for block in manifest["blocks"]:
        for _, offset, count in array_chunks(block["count"], limit):
            first = block["first"] + offset
            chunks.append((write_array_script(manifest, job, number, first, count), first, count, block["after"]))
            number += 1
    return chunks, (write_merge_script(manifest, job) if manifest["merges"] else None)


def afterok(tasks, indices):
    return "--dependency=afterok:" + ":".join(tasks[index]["slurm_id"] for index in indices)


def submit_to_slurm(manifest, job, hold):
    """Submits the arrays (a split frame's tiles after its export), then each frame's merge after
    its tiles. If Slurm refuses one part, what was submitted is cancelled: no half job runs."""
    tasks = manifest["tasks"]
    chunks, merge_script = write_scripts(manifest, job, max(1, slurm.max_array_size()))
    arrays, merges = [], {}
    manifest["slurm"] = {"arrays": arrays, "merges": merges, "submitted": time.time()}
    try:
        for script, offset, count, after in chunks:
            options = (["--hold"] if hold else []) + ([afterok(tasks, after), "--kill-on-invalid-dep=yes"]
                                                      if after else [])
            job_id = slurm.sbatch(script, options)
            arrays.append({"job_id": job_id, "offset": offset, "count": count})
            for k in range(count):
                tasks[offset + k]["slurm_id"] = f"{job_id}_{k}"
        for frame, merge in manifest["merges"].items():
            merge["slurm_id"] = slurm.sbatch(merge_script, [afterok(tasks, merge["tasks"]), "--kill-on-invalid-dep=yes"],
                                             [frame])
            merges[frame] = merge["slurm_id"]
    except slurm.SlurmError:
        slurm.cancel(job_status.slurm_ids(manifest))
        manifest["cancelled"] = time.time()
        raise


def submit(args):
    blend = os.path.abspath(args.blend)
    if not os.path.isfile(blend):
        raise FarmError(f"no .blend file at {blend}")
    frames = spec.parse_frames(args.frames)
    tiles = spec.parse_tiles(args.tiles) if args.tiles else None
    pattern = absolute_pattern(args.output)
    directory = output_directory(pattern, blend)
    problem = writable_directory(directory)
    if problem:
        raise FarmError(f"cannot write to the output directory: {problem}")
    if not args.dry_run and not slurm.available():
        raise FarmError("Slurm's sbatch is not on PATH: submit from a machine of the cluster (or make farm-up)")

    if tiles is not None:
        check_tile_python(args.python)
    info = probe_scene(args, blend, pattern, frames)
    if not info["has_camera"]:
        raise FarmError(f"scene '{info['scene']}' of {blend} has no camera: every frame would fail")
    outside = [frame for frame in frames if not info["frame_start"] <= frame <= info["frame_end"]]
    if outside and not args.outside_range:
        raise FarmError(f"frames {spec.frame_ranges(outside)} are outside the scene's frame range "
                        f"{info['frame_start']}-{info['frame_end']} (Output Properties > Frame Range); "
                        "pass --outside-range to render them anyway")
    if tiles is not None:
        spec.tile_rects(info["width"], info["height"], *tiles)   # refuses more tiles than pixels
    if tiles is not None and info["use_border"]:
        print("morpho-farm: note: the scene's own Render Region is replaced by the tiles", file=sys.stderr)
    for image in set(info["images"].values()):
        problem = writable_directory(os.path.dirname(image))
        if problem:
            raise FarmError(f"cannot write to the output directory: {problem}")

    skipped = [frame for frame in frames if args.skip_existing and os.path.isfile(info["images"][str(frame)])]
    todo = [frame for frame in frames if frame not in skipped]
    if skipped:
        print(f"morpho-farm: skipping frames {spec.frame_ranges(skipped)}: their images exist")
    if not todo:
        print("morpho-farm: nothing to render")
        return 0

    stem = os.path.splitext(os.path.basename(blend))[0]
    root = args.job_dir or os.path.join(os.path.dirname(info["images"][str(todo[0])]), ".morpho-farm",
                                        f"{stem}-{time.strftime('%Y%m%d-%H%M%S')}-{os.getpid()}")
    job = JobDir(root)
    if job.exists():
        raise FarmError(f"{root} already holds a job: choose another --job-dir")
    job.create()
    copy_tool(job)
    tasks, merges, blocks = plan_tasks(todo, info, tiles, args)
    manifest = {
        "version": 2, "created": time.time(), "stem": stem, "blend": blend, "output": pattern,
        "format": args.format, "frames": todo, "skipped": skipped, "tiles": list(tiles) if tiles else None,
        "samples": args.samples, "cpus_per_task": args.cpus_per_task, "partition": args.partition,
        "mem": args.mem, "time": args.time, "max_parallel": args.max_parallel, "sbatch_args": args.sbatch_arg,
        "blender": args.blender, "python": args.python, "keep_tiles": args.keep_tiles,
        "addon_scripts": addon_scripts(args.addon, job), "scene": {k: v for k, v in info.items() if k != "images"},
        "tasks": tasks, "merges": merges, "blocks": blocks,
    }
    job.save(manifest)
    if args.dry_run:
        write_scripts(manifest, job, slurm.max_array_size() if slurm.available() else 1001)
        print(f"morpho-farm: job written to {root} (not submitted: --dry-run)")
        return 0
    try:
        submit_to_slurm(manifest, job, args.hold)
    finally:
        job.save(manifest)
    ids = [array["job_id"] for array in manifest["slurm"]["arrays"]]
    merge_ids = sorted(manifest["slurm"]["merges"].values(), key=int)
    what = f"{len(todo)} frames" + (f" x (an export + {tiles[0] * tiles[1]} tiles + a merge)" if tiles else "")
    print(f"morpho-farm: submitted {what} as Slurm job {','.join(ids)}"
          + (f" (merges {merge_ids[0]}-{merge_ids[-1]})" if merge_ids else ""))
    print(f"morpho-farm: job directory {root}")
    print(f"morpho-farm: follow it with: morpho-farm status {root}")
    if args.wait:
        return wait(job, args.poll)
    return 0


# ----------------------------------------------------------------------------- status, cancel


def resolve_job(text):
    """A job directory, its job.json, or a Slurm job id of one of its jobs."""
    if os.path.isdir(text) or os.path.isfile(text):
        root = os.path.dirname(os.path.abspath(text)) if os.path.isfile(text) else text
        return JobDir(root)
    if text.split("_")[0].isdigit():
        command = slurm.job_command(text.split("_")[0])
        if command is None:
            raise FarmError(f"Slurm does not know job {text} (any more): pass its job directory instead")
        return JobDir(os.path.dirname(command))
    raise FarmError(f"{text} is neither a job directory nor a Slurm job id")


def format_rows(manifest, rows):
    lines = []
    for row in rows:
        seconds = f"{row['seconds']:.1f} s" if row["seconds"] else ""
        detail = row["message"] or (row["image"] if row["state"] == "done" else "")
        lines.append(f"  frame {row['frame']:>5}  {row['state'].upper() if row['state'] == 'failed' else row['state']:<9}"
                     f" {row['node'] or '-':<10} {seconds:>8}  {detail}")
    counts = {state: sum(row["state"] == state for row in rows) for state in
              ("done", "failed", "running", "pending", "cancelled")}
    summary = ", ".join(f"{count} {state}" for state, count in counts.items() if count)
    return lines, summary


def report(job, as_json=False):
    manifest = job.load()
    rows, note = job_status.gather(job, manifest)
    if as_json:
        print(json.dumps({"job": job.root, "frames": rows, "note": note}, indent=1, default=str))
    else:
        tiles = manifest.get("tiles")
        ids = ",".join(job_status.slurm_ids(manifest)[:4]) + ("..." if len(job_status.slurm_ids(manifest)) > 4 else "")
        print(f"job {job.root}\n  {os.path.basename(manifest['blend'])}, frames {spec.frame_ranges(manifest['frames'])}"
              + (f", {tiles[0]}x{tiles[1]} tiles" if tiles else "") + f", Slurm jobs {ids}")
        lines, summary = format_rows(manifest, rows)
        print("\n".join(lines))
        print(f"  {summary}")
        if note:
            print(f"  ({note})")
    return rows


def status(args):
    rows = report(resolve_job(args.job), args.json)
    return 1 if any(row["state"] == "failed" for row in rows) else 0


def wait(job, poll):
    while job_status.active(job.load()):
        time.sleep(poll)
    rows = report(job)
    return 0 if all(row["state"] == "done" for row in rows) else 1


def cancel(args):
    job = resolve_job(args.job)
    manifest = job.load()
    slurm.cancel(job_status.slurm_ids(manifest))
    manifest["cancelled"] = time.time()
    job.save(manifest)
    print(f"morpho-farm: cancelled Slurm jobs {','.join(job_status.slurm_ids(manifest))}")
    report(job)
    return 0


# ----------------------------------------------------------------------------- main


def parser():
    top = argparse.ArgumentParser(prog="morpho-farm", description="Morpho renders on a Slurm cluster (docs/FARM.md).")
    commands = top.add_subparsers(dest="command", required=True)
    sub = commands.add_parser("submit", help="render frames (or split frames) of a .blend as a Slurm job array")
    sub.add_argument("--blend", required=True, help="the .blend file, on a filesystem the nodes share")
    sub.add_argument("--frames", required=True, help="A-B, N, or a comma list of them")
    sub.add_argument("--output", required=True,
                     help="output path as Blender's -o: '#' runs become the frame number, '//' is the .blend's folder")
    sub.add_argument("--tiles", help="CxR: split each frame into C columns x R rows, one task each, then merge")
    sub.add_argument("--samples", type=int, help="override the scene's Morpho samples")
    sub.add_argument("--partition", help="Slurm partition (default: the cluster's default)")
    sub.add_argument("--wait", action="store_true", help="wait for the job, print its status, exit 1 if a frame failed")
    sub.add_argument("--skip-existing", action="store_true", help="leave out frames whose image exists")
    sub.add_argument("--format", default="OPEN_EXR_MULTILAYER", choices=FORMATS, help="image format (default: multilayer EXR)")
    sub.add_argument("--cpus-per-task", type=int, default=1, help="CPUs (render threads) per task (default 1)")
    sub.add_argument("--mem", help="sbatch --mem per task, e.g. 8G")
    sub.add_argument("--time", help="sbatch --time per task, e.g. 2:00:00")
    sub.add_argument("--max-parallel", type=int, help="run at most this many tasks at once (array %%N)")
    sub.add_argument("--sbatch-arg", action="append", default=[], help="extra sbatch option, e.g. --sbatch-arg=--qos=low")
    sub.add_argument("--addon", help="build/morpho_addon.zip (unpacked into the job directory) or a scripts "
                                     "directory with addons/morpho, for the workers' Blender (default: their own)")
    sub.add_argument("--blender", default="blender", help="Blender on the nodes (and here, to read the scene)")
    sub.add_argument("--python", default=sys.executable, help="Python 3 on the nodes that runs the tasks")
    sub.add_argument("--job-dir", help="where the job's scripts, logs and records go (default: OUTPUT's folder/.morpho-farm/...)")
    sub.add_argument("--keep-tiles", action="store_true", help="keep the tile images after merging")
    sub.add_argument("--hold", action="store_true", help="submit the tasks held (start them with scontrol release)")
    sub.add_argument("--outside-range", action="store_true", help="allow frames outside the scene's frame range")
    sub.add_argument("--dry-run", action="store_true", help="write the job directory and scripts, do not submit")
    sub.add_argument("--poll", type=float, default=2.0, help="seconds between checks with --wait")
    for name, text in (("status", "where a job stands, frame by frame"), ("cancel", "cancel a job's tasks")):
        command = commands.add_parser(name, help=text)
        command.add_argument("job", help="job directory (printed by submit) or a Slurm job id")
        if name == "status":
            command.add_argument("--json", action="store_true")
    task = commands.add_parser("task", help="(on a node) run task INDEX of a job")
    task.add_argument("job_dir")
    task.add_argument("index", type=int)
    merge = commands.add_parser("merge", help="(on a node) assemble FRAME of a job from its tiles")
    merge.add_argument("job_dir")
    merge.add_argument("frame", type=int)
    return top


def main(argv=None):
    args = parser().parse_args(argv)
    try:
        if args.command == "submit":
            return submit(args)
        if args.command == "status":
            return status(args)
        if args.command == "cancel":
            return cancel(args)
        from . import task
        if args.command == "task":
            return task.run_render(args.job_dir, args.index)
        return task.run_merge(args.job_dir, args.frame)
    except (FarmError, spec.SpecError, slurm.SlurmError, FileNotFoundError) as error:
        print(f"morpho-farm: error: {error}", file=sys.stderr)
        return 2
