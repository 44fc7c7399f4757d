"""Headless renders as render farms run them: `blender -b scene.blend -E MORPHO -o ... -f 1`.

Blender's exit status, the files it writes and the lines it prints are what a pipeline sees:
success writes the frame and exits 0, an error exits 1 without a frame, Ctrl-C cancels."""

import harness


def make_blend(directory, variant, width=64, height=48):
    path = directory / f"{variant}.blend"
    run = harness.run_blender(["--python-exit-code", "1", "--python",
                               harness.SCRIPTS / "make_scene.py", "--", path, variant, width, height])
    run.assert_clean()
    assert path.exists(), run.output
    return path


def render_args(blend, frame_pattern, file_format="OPEN_EXR"):
    return ["--addons", "morpho", blend, "-E", "MORPHO", "-o", frame_pattern, "-F", file_format,
            "-f", "1"]


def test_frame_renders_and_is_written(tmp_path):
    blend = make_blend(tmp_path, "basic")
    run = harness.run_blender(render_args(blend, tmp_path / "frame_#"))
    run.assert_clean()
    assert run.returncode == 0
    assert any("Done | Export" in line for line in run.output.splitlines())
    (frame,) = tmp_path.glob("frame_1.exr")
    # Read the frame back with a second Blender (the EXR reader the artist's Blender uses).
    check = harness.run_blender(["--python-expr",
                                 "import bpy, numpy as np; im = bpy.data.images.load(%r); "
                                 "p = np.empty(len(im.pixels), np.float32); im.pixels.foreach_get(p); "
                                 "print('STATS', im.size[0], im.size[1], float(p.std()), "
                                 "bool(np.isfinite(p).all()))" % str(frame)])
    (stats,) = check.lines("STATS")
    _, width, height, std, finite = stats.split()
    assert (int(width), int(height)) == (64, 48)
    assert float(std) > 0.01 and finite == "True"     # a picture, not a blank frame


def test_missing_camera_fails_the_frame(tmp_path):
    blend = make_blend(tmp_path, "no_camera")
    run = harness.run_blender(render_args(blend, tmp_path / "frame_#"))
    run.assert_clean()
    assert run.returncode == 1 and "no camera" in run.output.lower()
    assert not list(tmp_path.glob("frame_*"))


def test_ctrl_c_cancels_the_render_cleanly(tmp_path):
    blend = make_blend(tmp_path, "slow", 1920, 1080)
    output, stopped_after = harness.interrupt_blender(render_args(blend, tmp_path / "frame_#"), "Rendering")
    assert stopped_after is not None, "the render never started:\n" + output
    assert not any(marker in output for marker in harness.FAILURE_MARKERS), output
    assert "Morpho: render cancelled" in output
    assert "Done | Export" not in output
    assert stopped_after < 20, f"took {stopped_after:.1f} s to stop"   # a guard, not a benchmark
    assert not list(tmp_path.glob("frame_*"))  # Blender writes no frame for a cancelled render
