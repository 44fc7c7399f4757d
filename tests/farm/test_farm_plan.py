"""The farm's plain parts, without Slurm or Blender: frame lists, how a frame is cut into tiles,
the chain of tasks of a split frame, how spectral tiles are pasted, and how a task tells why
Blender (or a tile's Python) failed."""
import os
import pathlib
import signal
import sys

import numpy as np
import pytest

from morpho_farm import merge, spec, task


def test_frames_are_read_as_blender_users_write_them():
    assert spec.parse_frames("7") == [7]
    assert spec.parse_frames("1-3,10, 20-21") == [1, 2, 3, 10, 20, 21]
    assert spec.parse_frames("2-4,3-5") == [2, 3, 4, 5]       # each frame once
    assert spec.parse_frames("-2-1") == [-2, -1, 0, 1]         # Blender allows negative frames
    assert spec.frame_ranges([5, 1, 2, 3, 7, 8]) == "1-3,5,7-8"
    for bad in ("", "1-", "a-b", "1..3"):
        with pytest.raises(spec.SpecError):
            spec.parse_frames(bad)
    with pytest.raises(spec.SpecError, match="empty"):
        spec.parse_frames("5-2")


@pytest.mark.parametrize("width,height,columns,rows", [(61, 45, 2, 2), (3840, 2160, 4, 4), (7, 5, 7, 5), (1000, 3, 3, 1)])
def test_tiles_cover_the_frame_exactly_once(width, height, columns, rows):
    tiles = spec.tile_rects(width, height, columns, rows)
    assert len(tiles) == columns * rows
    cover = np.zeros((height, width), int)
    for t in tiles:
        cover[t["y0"]:t["y1"], t["x0"]:t["x1"]] += 1
    assert (cover == 1).all()
    widths = {t["x1"] - t["x0"] for t in tiles}
    assert max(widths) - min(widths) <= 1
    merge.check_cover([(t, "") for t in tiles], width, height)


def test_more_tiles_than_pixels_is_refused():
    with pytest.raises(spec.SpecError, match="only 3x2 pixels"):
        spec.tile_rects(3, 2, 4, 1)
    assert spec.parse_tiles("4x4") == (4, 4) and spec.parse_tiles("3X2") == (3, 2)
    with pytest.raises(spec.SpecError):
        spec.parse_tiles("4")


def test_a_split_frame_is_an_export_then_its_tiles_then_a_merge():
    """The chain Slurm runs: every frame's export (Blender, once), the frame's tiles after its
    export (plain Python), its merge after its tiles (Blender writes the frame)."""
    from types import SimpleNamespace
    from morpho_farm import cli

    info = {"width": 61, "height": 45, "images": {"1": "/o/1.exr", "2": "/o/2.exr"}}
    tasks, merges, blocks = cli.plan_tasks([1, 2], info, (2, 2), SimpleNamespace(format="OPEN_EXR_MULTILAYER"))
    assert [task["kind"] for task in tasks] == ["export"] * 2 + ["tile"] * 8
    assert [task["index"] for task in tasks] == list(range(10))
    assert blocks == [{"first": 0, "count": 2, "after": []}, {"first": 2, "count": 4, "after": [0]},
                      {"first": 6, "count": 4, "after": [1]}]
    assert {task["export"] for task in tasks[6:]} == {"frame_0002_export"}
    assert merges["2"]["tasks"] == [6, 7, 8, 9] and merges["2"]["export"] == "frame_0002_export"
    tasks, merges, blocks = cli.plan_tasks([1, 2], info, None, SimpleNamespace(format="PNG"))
    assert [task["kind"] for task in tasks] == ["frame", "frame"] and merges == {}
    assert blocks == [{"first": 0, "count": 2, "after": []}]


def test_pasting_commands_add_the_tiles_in_a_balanced_tree():
    tiles = spec.tile_rects(10, 6, 2, 1)
    command = merge.assemble_command("out.exr", [(tiles[0], "a.exr"), (tiles[1], "b.exr")], 10, 6)
    assert command == ["oiiotool", "--threads", "1", "a.exr", "b.exr",
                       "--add", "--fullsize", "10x6+0+0", "-d", "float", "--compression", "zip", "-o", "out.exr"]
    # More tiles: a balanced tree of additions over the tiles in row order (halves are bands),
    # each tile read once; the order the tiles come in does not matter.
    grid = spec.tile_rects(8, 8, 2, 4)
    command = merge.assemble_command("out.exr", [(rect, f"{rect['x0']}_{rect['y0']}.exr") for rect in reversed(grid)],
                                     8, 8)
    assert command[3:-8] == ["0_0.exr", "4_0.exr", "--add", "0_2.exr", "4_2.exr", "--add", "--add",
                             "0_4.exr", "4_4.exr", "--add", "0_6.exr", "4_6.exr", "--add", "--add", "--add"], command
    overlapping = [({"x0": 0, "y0": 0, "x1": 6, "y1": 6}, "a"), (tiles[1], "b")]
    with pytest.raises(merge.MergeError, match="overlap"):
        merge.check_cover(overlapping, 10, 6)
    with pytest.raises(merge.MergeError, match="cover"):
        merge.check_cover([(tiles[0], "a")], 10, 6)


def test_a_task_tells_why_blender_failed():
    assert "Engine 'MORPHO' not available" in task.blender_problem(
        1, "Error: Engine 'MORPHO' not available for scene 'Scene' (an add-on may need ...)\n")
    assert "SIGKILL" in task.blender_problem(-9, "Fra:1 | Rendering 10%\n")
    assert task.blender_problem(-9, "", "the tile's Python").startswith("the tile's Python was killed by signal SIGKILL")
    assert task.blender_problem(1, "Error: Morpho: cannot read the frame's export: x\n", "the tile's Python") == \
        "Morpho: cannot read the frame's export: x"
    assert task.blender_problem(1, "Read blend\nError: Morpho: cannot render this scene: no camera\n") == \
        "Morpho: cannot render this scene: no camera"
    # Blender exits 0 after a Python exception in a script: the traceback decides.
    traceback = ("Error: Python: Traceback (most recent call last):\n  File \"x.py\", line 1\n"
                 "AttributeError: 'Scene' object has no attribute 'morpho'\n")
    assert "AttributeError: 'Scene' object has no attribute 'morpho'" in task.blender_problem(0, traceback)
    assert task.blender_problem(0, "Fra:1 ... | Done | Export 3 ms | Render 9 ms\nSaved: 'x.exr'\n") is None


def test_the_phase_times_come_from_the_addons_status_line():
    line = "Fra:1 Mem:9M | Time:00:00.12 | Done | Export 146 ms | Build 12 ms | BVH 174 ms | Render 8.06 s | 0.7 Mrays/s"
    assert task.phase_seconds(line) == {"export": 0.146, "build": 0.012, "bvh": 0.174, "render": 8.06}
    assert task.phase_seconds("no status") == {}


def test_jobs_larger_than_a_slurm_array_are_split():
    from morpho_farm import cli

    assert cli.array_chunks(2500, 1001) == [(0, 0, 1001), (1, 1001, 1001), (2, 2002, 498)]
    assert cli.array_chunks(3, 1001) == [(0, 0, 3)]


def test_status_joins_the_tasks_records_with_slurms_states(tmp_path):
    """A record decides when there is one; Slurm's state fills in what no record says (pending,
    running, or killed before the task could write its result)."""
    from morpho_farm import status
    from morpho_farm.jobdir import JobDir

    job = JobDir(tmp_path)
    job.create()
    job.set_state("frame_0001", "done", seconds=2.0)
    job.set_state("frame_0002", "failed", message="frame 2: Blender wrote no image")
    job.set_state("frame_0003", "running", log="/x/frame_0003.log")
    tasks = [{"name": f"frame_{f:04d}", "frame": f, "tile": None, "image": f"/o/{f}.exr", "slurm_id": f"9_{f - 1}"}
             for f in (1, 2, 3, 4, 5)]
    manifest = {"frames": [1, 2, 3, 4, 5], "tasks": tasks, "merges": {}}
    slurm_states = {"9_0": ("COMPLETED", "vm", "None"), "9_1": ("FAILED", "vm", "NonZeroExitCode"),
                    "9_2": ("OUT_OF_MEMORY", "vm", "None"), "9_3": ("PENDING", "", "Resources"),
                    "9_4": ("RUNNING", "vm", "None")}
    rows = {row["frame"]: row for row in status.frame_statuses(job, manifest, slurm_states)}
    assert [rows[f]["state"] for f in (1, 2, 3, 4, 5)] == ["done", "failed", "failed", "pending", "running"]
    assert rows[2]["message"] == "frame 2: Blender wrote no image"
    assert "OUT_OF_MEMORY" in rows[3]["message"] and "/x/frame_0003.log" in rows[3]["message"]
    assert "Resources" in rows[4]["message"]
    # A split frame: one failed tile fails the frame, and names the tile.
    job.set_state("frame_0006_tile_0x0", "done")
    job.set_state("frame_0006_tile_1x0", "failed", message="frame 6, tile 1x0 (x 5-10, y 0-6): killed")
    manifest = {"frames": [6], "merges": {"6": {"name": "frame_0006_merge", "image": "/o/6.exr", "slurm_id": "12"}},
                "tasks": [{"name": f"frame_0006_tile_{c}x0", "frame": 6, "tile": {}, "image": "/o/6.exr",
                           "slurm_id": f"11_{c}"} for c in (0, 1)]}
    (row,) = status.frame_statuses(job, manifest, {"11_0": ("COMPLETED", "vm", ""), "11_1": ("FAILED", "vm", "")})
    assert row["state"] == "failed" and "tile 1x0" in row["message"] and "not assembled" in row["message"]


def _run_in_fork(tmp_path, target):
    """run_logged of `target` in a forked child (a tile's process when the tile's Python is the
    task's own): (exit status, the output it logged)."""
    pids = []
    returncode, text, _, cpu = task.run_logged(target, None, str(tmp_path / "task.log"), "== header ==",
                                               task._Terminate(), pids.append)
    assert len(pids) == 1 and pids[0] != os.getpid() and cpu >= 0.0
    return returncode, text


def test_a_tile_in_a_forked_child_exits_and_reports_as_its_own_python_would(tmp_path):
    def prints_and_exits():
        print("Done | Export 1 ms | Render 2 ms")
        sys.exit(3)

    def fails_as_the_tile_script_does():
        print("Error: Morpho: cannot read the frame's export: damaged", flush=True)
        sys.exit(1)

    def raises():
        raise ValueError("a bug")

    returncode, text = _run_in_fork(tmp_path, prints_and_exits)
    assert returncode == 3 and "Done | Export 1 ms" in text and "== header ==" not in text
    returncode, text = _run_in_fork(tmp_path, fails_as_the_tile_script_does)
    assert returncode == 1
    assert task.blender_problem(returncode, text, "the tile's Python") == "Morpho: cannot read the frame's export: damaged"
    returncode, text = _run_in_fork(tmp_path, raises)
    assert returncode == 1 and "Traceback (most recent call last)" in text
    assert task.blender_problem(returncode, text, "the tile's Python").startswith(
        "a Python error in the tile's Python: ValueError: a bug")
    returncode, text = _run_in_fork(tmp_path, lambda: os.kill(os.getpid(), signal.SIGKILL))
    assert returncode == -signal.SIGKILL
    assert "killed by signal SIGKILL" in task.blender_problem(returncode, text, "the tile's Python")
    assert signal.getsignal(signal.SIGTERM) is not signal.SIG_DFL    # the parent's handler stays


def test_a_tile_forks_only_when_its_python_is_the_tasks_own(tmp_path):
    assert task.same_interpreter(sys.executable)
    assert callable(task.tile_command({"python": sys.executable}, "request.json"))
    other = tmp_path / "python3"
    other.write_text("#!/bin/sh\n")
    other.chmod(0o755)
    command = task.tile_command({"python": str(other)}, "request.json")
    assert command[0] == str(other) and command[1].endswith("tile_render.py") and command[2] == "request.json"
    assert not task.same_interpreter(str(tmp_path / "missing"))


def test_the_jobs_python_is_compiled_once_at_submit(tmp_path):
    """submit byte-compiles its copy of morpho_farm (cli.copy_tool) and an unpacked add-on:
    a task's Python, which writes no bytecode here (PYTHONDONTWRITEBYTECODE), loads the
    compiled files instead of compiling every module again."""
    import subprocess

    from morpho_farm import cli
    from morpho_farm.jobdir import JobDir

    job = JobDir(str(tmp_path / "job"))
    job.create()
    cli.copy_tool(job)
    tool = tmp_path / "job" / "tool"
    assert (tool / "morpho_farm" / "__pycache__").is_dir()
    env = dict(os.environ, PYTHONDONTWRITEBYTECODE="1")
    run = subprocess.run([sys.executable, "-v", "-c", "import morpho_farm.task"], cwd=tool, env=env,
                         capture_output=True, text=True, check=True)
    loaded = [line for line in run.stderr.splitlines() if "morpho_farm" in line and "code object from" in line]
    assert any(line.endswith(".pyc'") and "task.cpython" in line for line in loaded), run.stderr[-2000:]


def test_a_nodes_task_starts_without_site_and_adds_it_when_an_import_needs_it(tmp_path):
    """The batch scripts run `python3 -S morpho-farm task|merge` (no site: ~0.015 CPU s of every
    task); morpho-farm puts site_on_demand last on sys.meta_path, so an import only site-packages
    hold (numpy here: the hybrid passes of a render without spectral work) still works, and the
    processes that import only the standard library and the add-on never pay for site."""
    import subprocess

    from morpho_farm import cli

    manifest = {"python": sys.executable}
    job = type("Job", (), {"path": lambda self, *parts: str(tmp_path.joinpath(*parts))})()
    command = cli.tool_command(manifest, job, "task", "JOB")
    assert command.split()[:2] == [sys.executable, "-S"], command
    tool = pathlib.Path(cli.__file__).resolve().parents[1] / "morpho-farm"
    # morpho-farm's own start (up to its node commands), then an import only site-packages hold
    probe = ("import sys; code = open({tool!r}).read().split('def node_command')[0]; "
             "exec(compile(code, {tool!r}, 'exec'), {{'__file__': {tool!r}}}); "
             "print('site' in sys.modules); import numpy; print('site' in sys.modules, numpy.__name__)")
    run = subprocess.run([sys.executable, "-S", "-c", probe.format(tool=str(tool))], capture_output=True, text=True)
    assert run.returncode == 0, run.stderr[-2000:]
    assert run.stdout.split() == ["False", "True", "numpy"], run.stdout
    bare = subprocess.run([sys.executable, "-S", "-c", "import numpy"], capture_output=True, text=True)
    assert bare.returncode != 0 and "No module named 'numpy'" in bare.stderr   # what the finder repairs
    missing = subprocess.run([sys.executable, "-S", "-c", probe.format(tool=str(tool)).replace("import numpy",
                                                                                              "import no_such_module")],
                             capture_output=True, text=True)
    assert "No module named 'no_such_module'" in missing.stderr              # still an ImportError
