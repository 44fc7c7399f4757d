"""farm/morpho-farm on a real Slurm (issue 17): a 3-frame animation and a 2x2-split frame match
the frames rendered here, requeued tasks reproduce their frame, and bad input ends as a clear
message (before submitting, or as the failed task that names its frame, tile and log) while the
other frames stay intact. Tiny frames and few samples: each task is mostly Blender's start."""
import json
import os
import pathlib
import signal
import subprocess
import sys
import time

import pytest

from farm_harness import ADDON_ZIP, FARM, HERE, channel_names, exr_difference, exr_metadata, farm, harness


def job_dir_of(result):
    line = next(line for line in result.stdout.splitlines() if "job directory" in line)
    return pathlib.Path(line.split("job directory", 1)[1].strip())


def manifest_of(job):
    return json.loads((job / "job.json").read_text())


def state_of(job, name):
    path = job / "state" / f"{name}.json"
    return json.loads(path.read_text()) if path.exists() else {}


def submit(conf, blend, output, *extra, env=None):
    return farm(conf, "submit", "--blend", blend, "--output", output, "--addon", ADDON_ZIP, *extra, env=env)


@pytest.fixture(scope="module")
def animation(cluster, scene_blend, tmp_path_factory):
    """Frames 1-3, one task each (the job's first run)."""
    out = tmp_path_factory.mktemp("farm_animation")
    result = submit(cluster, scene_blend, out / "shot_####", "--frames", "1-3", "--wait")
    assert result.returncode == 0, result.stdout + result.stderr
    return out, job_dir_of(result), result


def test_animation_frames_equal_the_local_renders_bit_for_bit(animation, local_frames):
    out, job, result = animation
    assert result.stdout.count(" done ") == 3, result.stdout
    for frame, (local_image, local_spectral) in local_frames.items():
        image = out / f"shot_{frame:04d}.exr"
        assert channel_names(image) == channel_names(local_image)       # Combined and every pass
        same, worst, text = exr_difference(image, local_image)
        assert same, f"frame {frame}: max difference {worst}\n{text}"
        record = state_of(job, f"frame_{frame:04d}")
        (spectral,) = [item["final"] for item in record["outputs"]["spectral"]]
        assert pathlib.Path(spectral).exists()
        same, worst, text = exr_difference(spectral, local_spectral)
        assert same, f"frame {frame} spectral EXR: max difference {worst}\n{text}"
    # An animation, not three copies: the ball moves between frames.
    assert not exr_difference(out / "shot_0001.exr", out / "shot_0003.exr", 1e-3)[0]


@pytest.fixture(scope="module")
def split_frame(cluster, scene_blend, tmp_path_factory):
    """Frame 2 in 2x2 tiles: (output folder, job directory)."""
    out = tmp_path_factory.mktemp("farm_split")
    result = submit(cluster, scene_blend, out / "shot_####", "--frames", "2", "--tiles", "2x2", "--wait")
    assert result.returncode == 0, result.stdout + result.stderr
    return out, job_dir_of(result)


def test_a_split_frame_equals_the_whole_frame(split_frame, local_frames):
    tmp_path, job = split_frame
    manifest = manifest_of(job)
    assert len(manifest["tasks"]) == 5 and list(manifest["merges"]) == ["2"]
    tiles = [task["tile"] for task in manifest["tasks"][1:]]
    assert {(t["x0"], t["x1"]) for t in tiles} == {(0, 30), (30, 61)}   # not on 8-pixel packet edges
    local_image, local_spectral = local_frames[2]
    image = tmp_path / "shot_0002.exr"
    assert channel_names(image) == channel_names(local_image)
    close, worst, text = exr_difference(image, local_image, 1e-5)
    assert close, f"split frame vs whole frame: max difference {worst}\n{text}"
    merged = state_of(job, "frame_0002_merge")
    (spectral,) = merged["outputs"]["spectral"]
    close, worst, text = exr_difference(spectral, local_spectral, 1e-5)
    assert close, f"split spectral EXR vs whole: max difference {worst}\n{text}"
    assert not list((job / "render").iterdir())      # the tiles are removed once merged
    assert not list((job / "export").iterdir())      # and the frame's export
    # The chain: the export in Blender, the tiles in plain Python (no Blender start), the merge in Blender.
    kinds = [task["kind"] for task in manifest["tasks"]]
    assert kinds == ["export"] + ["tile"] * 4, kinds
    for task in manifest["tasks"][1:]:
        log = (job / "logs" / f"{task['name']}.log").read_text()
        assert "Done | Export" in log and "Blender" not in log, log
        assert state_of(job, task["name"])["phases"]["render"] > 0
    assert "Blender" in (job / "logs" / "frame_0002_export.log").read_text()
    # The merge of a multilayer EXR is plain Python too, with the header Blender writes: the
    # same metadata (Cryptomatte manifests, BlenderMultiChannel, the scene's fields) as the frame
    # Blender rendered, but for the date and the render time.
    merge_log = (job / "logs" / "frame_0002_merge.log").read_text()
    assert "Merged 4 tiles" in merge_log and "Blender" not in merge_log, merge_log
    assert exr_metadata(image) == exr_metadata(local_image)


def test_a_merged_frame_reads_in_blender_as_the_whole_frame(split_frame, local_frames):
    """Blender reads the merged file as the frame it rendered: a multilayer image with the same
    passes in its Image node, and the Cryptomatte node finds the same layers in its metadata."""
    out, _ = split_frame
    run = harness.run_blender(["--python", HERE / "scripts" / "read_back.py", "--", out / "shot_0002.exr",
                               local_frames[2][0]])
    run.assert_clean()
    line = next(line for line in run.output.splitlines() if line.startswith("READ-BACK "))
    merged, local = json.loads(line.split(" ", 1)[1])
    assert merged["type"] == "MULTILAYER" and "CryptoObject00" in merged["outputs"], merged
    assert merged == local


def test_a_split_png_frame_equals_the_whole_png_frame(cluster, scene_blend, tmp_path):
    """An 8-bit format: the merge hands Blender the tiles' float passes and Blender applies its
    colour management (the scene's view transform) once, to the whole frame, as the frame task
    does: the PNG equals the one Blender writes for the whole frame."""
    local = harness.run_blender(["--addons", "morpho", scene_blend, "-E", "MORPHO", "-o", tmp_path / "local_####",
                                 "-F", "PNG", "-t", "2", "-f", "2"])
    local.assert_clean()
    result = submit(cluster, scene_blend, tmp_path / "shot_####", "--frames", "2", "--tiles", "2x1", "--format", "PNG",
                    "--wait")
    assert result.returncode == 0, result.stdout + result.stderr
    same, worst, text = exr_difference(tmp_path / "shot_0002.png", tmp_path / "local_0002.png")
    assert same, f"split PNG vs whole PNG: max difference {worst}\n{text}"
    job = job_dir_of(result)
    assert "Blender" in (job / "logs" / "frame_0002_merge.log").read_text()   # colour management: Blender merges


def test_a_requeued_task_renders_its_frame_again_bit_for_bit(cluster, animation, local_frames):
    """What Slurm does when a node dies under a --requeue task: the task runs again from the
    start. (`scontrol requeue` is the same path without killing a node; StartTime=now skips
    the delay Slurm puts before a requeued job.)"""
    out, job, _ = animation
    task = manifest_of(job)["tasks"][0]
    env = dict(os.environ, SLURM_CONF=cluster)
    shown = subprocess.run(["scontrol", "show", "job", task["slurm_id"]], capture_output=True, text=True, env=env)
    assert "Requeue=1" in shown.stdout
    first = state_of(job, task["name"])
    assert subprocess.run(["scontrol", "requeue", task["slurm_id"]], env=env).returncode == 0
    subprocess.run(["scontrol", "update", f"JobId={task['slurm_id']}", "StartTime=now"], env=env)
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline:
        record = state_of(job, task["name"])
        if record.get("attempt", 1) > first["attempt"] and record.get("state") in ("done", "failed"):
            break
        time.sleep(0.5)
    assert record["state"] == "done" and record["attempt"] == first["attempt"] + 1, record
    same, worst, text = exr_difference(out / "shot_0001.exr", local_frames[1][0])
    assert same, f"max difference {worst}\n{text}"
    assert "attempt 2" in (job / "logs" / "frame_0001.log").read_text()


def test_bad_input_is_refused_before_anything_is_submitted(cluster, scene_blend, tmp_path):
    no_camera = tmp_path / "no_camera.blend"
    made = harness.run_blender(["--python-exit-code", "1", "--python", harness.SCRIPTS / "make_scene.py", "--",
                                no_camera, "no_camera"])
    assert no_camera.exists(), made.output
    no_numpy = tmp_path / "python-without-numpy"     # a real Python, without site-packages (numpy)
    no_numpy.write_text(f"#!/bin/sh\nexec {sys.executable} -S \"$@\"\n")
    no_numpy.chmod(0o755)
    cases = [
        (["--blend", no_camera, "--frames", "1", "--output", tmp_path / "x_#"], "has no camera"),
        (["--blend", tmp_path / "missing.blend", "--frames", "1", "--output", tmp_path / "x_#"], "no .blend file"),
        (["--blend", scene_blend, "--frames", "2-5", "--output", tmp_path / "x_#"],
         "frames 4-5 are outside the scene's frame range 1-3"),
        (["--blend", scene_blend, "--frames", "1", "--output", "/proc/version/x_#"],
         "cannot write to the output directory"),
        (["--blend", scene_blend, "--frames", "3-1", "--output", tmp_path / "x_#"], "is empty"),
        (["--blend", scene_blend, "--frames", "1", "--output", tmp_path / "x_#", "--tiles", "2x1",
          "--python", no_numpy], "has no numpy"),
        (["--blend", scene_blend, "--frames", "1", "--output", tmp_path / "x_#", "--tiles", "62x1"],
         "the frame has only 61x45 pixels"),
    ]
    for args, message in cases:
        result = farm(cluster, "submit", *args)
        assert result.returncode == 2 and message in result.stderr, (args, result.stdout, result.stderr)
    assert not (tmp_path / ".morpho-farm").exists()


@pytest.mark.parametrize("tiles", [None, "2x1"])
def test_a_node_without_the_addon_is_a_clear_failed_task(cluster, scene_blend, tmp_path, tiles):
    no_addon = tmp_path / "empty_scripts"
    (no_addon / "addons").mkdir(parents=True)
    # No --addon: the workers' Blender finds what its user scripts hold, here nothing.
    result = farm(cluster, "submit", "--blend", scene_blend, "--frames", "1", "--output", tmp_path / "shot_####",
                  "--wait", *(["--tiles", tiles] if tiles else []), env={"BLENDER_USER_SCRIPTS": str(no_addon)})
    assert result.returncode == 1, result.stdout + result.stderr
    (line,) = [line for line in result.stdout.splitlines() if "frame     1" in line]
    # A split frame fails in its export (Blender), and its tiles never start (Slurm cancels them).
    task = "frame 1:" if tiles is None else "frame 1, exporting its scene for its tiles:"
    assert "FAILED" in line and "Engine 'MORPHO' not available" in line and task in line, line
    log = pathlib.Path(line.split(" log ", 1)[1].split(")", 1)[0])
    assert log.exists() and "MORPHO" in log.read_text()
    assert not (tmp_path / "shot_0001.exr").exists()


def test_a_failed_tile_leaves_the_other_frames_and_a_resubmit_renders_only_the_missing(
        cluster, scene_blend, local_frames, tmp_path):
    output = tmp_path / "shot_####"
    job = tmp_path / "job"
    victim = "frame_0002_tile_1x0"
    # The victim waits before rendering (the tiles' test hook, passed to the tasks by sbatch)...
    process = subprocess.Popen(
        [sys.executable, str(FARM), "submit", "--blend", scene_blend, "--output", output, "--addon", ADDON_ZIP,
         "--frames", "1-2", "--tiles", "2x1", "--job-dir", job, "--wait"],
        stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
        env=dict(os.environ, SLURM_CONF=cluster, MORPHO_FARM_DEBUG_PAUSE=f"{victim}:60"))
    # ... and dies (as when a node runs out of memory): kill it once it runs.
    deadline = time.monotonic() + 120
    killed = False
    while time.monotonic() < deadline and not killed:
        pid = state_of(job, victim).get("pid") if job.exists() else None
        if pid:
            os.kill(pid, signal.SIGKILL)
            killed = True
        time.sleep(0.05)
    output_text = process.communicate(timeout=300)[0]
    assert killed, output_text
    assert process.returncode == 1, output_text
    rows = {int(line.split()[1]): line for line in output_text.splitlines() if line.strip().startswith("frame ")}
    assert " done " in rows[1]
    assert "FAILED" in rows[2] and "frame 2, tile 1x0" in rows[2] and "SIGKILL" in rows[2], rows[2]
    assert f"{victim}.log" in rows[2]
    assert state_of(job, "frame_0002_merge") == {}               # the merge never ran
    frame1 = tmp_path / "shot_0001.exr"
    assert not (tmp_path / "shot_0002.exr").exists()
    close, worst, text = exr_difference(frame1, local_frames[1][0], 1e-5)
    assert close, f"max difference {worst}\n{text}"
    first_write = frame1.stat().st_mtime_ns

    again = farm(cluster, "submit", "--blend", scene_blend, "--output", output, "--addon", ADDON_ZIP,
                 "--frames", "1-2", "--tiles", "2x1", "--skip-existing", "--wait")
    assert again.returncode == 0, again.stdout + again.stderr
    assert "skipping frames 1:" in again.stdout
    assert [task["frame"] for task in manifest_of(job_dir_of(again))["tasks"]] == [2, 2, 2]   # export + 2 tiles
    assert frame1.stat().st_mtime_ns == first_write
    close, worst, text = exr_difference(tmp_path / "shot_0002.exr", local_frames[2][0], 1e-5)
    assert close, f"max difference {worst}\n{text}"


def test_status_and_cancel_of_a_held_job(cluster, scene_blend, tmp_path):
    result = submit(cluster, scene_blend, tmp_path / "shot_####", "--frames", "1-3", "--hold")
    assert result.returncode == 0, result.stdout + result.stderr
    job = job_dir_of(result)
    array_id = manifest_of(job)["slurm"]["arrays"][0]["job_id"]
    shown = farm(cluster, "status", array_id)            # by Slurm job id, as squeue shows it
    assert shown.returncode == 0 and shown.stdout.count(" pending ") == 3, shown.stdout
    assert "JobHeldUser" in shown.stdout
    cancelled = farm(cluster, "cancel", job)
    assert cancelled.returncode == 0, cancelled.stdout + cancelled.stderr
    deadline = time.monotonic() + 30
    while time.monotonic() < deadline:
        shown = farm(cluster, "status", job, "--json")
        states = [row["state"] for row in json.loads(shown.stdout)["frames"]]
        if states == ["cancelled"] * 3:
            break
        time.sleep(0.5)
    assert states == ["cancelled"] * 3, shown.stdout


def test_without_accounting_the_farm_says_so(cluster, monkeypatch):
    """The test cluster has no slurmdbd, like many small clusters: sacct cannot answer, and the
    farm tells that apart from an answer (status then says where its states come from)."""
    from morpho_farm import slurm

    monkeypatch.setenv("SLURM_CONF", cluster)
    states, why = slurm.accounting_states(["1"])
    assert states == {} and "accounting storage is disabled" in why.lower()
