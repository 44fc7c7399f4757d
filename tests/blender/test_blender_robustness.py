"""Issue 13 in the real Blender: a new user's broken file renders (with warnings) instead of
crashing Blender, an impossible resolution fails with a message, and Ctrl-C at every phase of a
render (export, build, BVH, tiles) cancels it cleanly. Each case runs `blender -b` as a farm does."""
import numpy as np
import pytest

import harness
from exr_channels import read_exr_channels
from test_blender_command_line import make_blend, render_args


def test_a_broken_file_renders_with_warnings_not_a_crash(tmp_path):
    blend = make_blend(tmp_path, "broken")
    run = harness.run_blender(render_args(blend, tmp_path / "frame_#"))
    run.assert_clean()
    assert run.returncode == 0, run.output[-3000:]
    assert list(tmp_path.glob("frame_1.exr")), run.output[-3000:]
    warnings = "\n".join(run.lines("Warning: Morpho:"))
    # Blender's scale 0 (keyframed and driven) and a NaN location: skipped, and said so.
    for name in ("'Hidden'", "'Driven'", "'NaNBall'"):
        assert name in warnings and "skipped" in warnings, (name, warnings)
    assert "NaNSpot" in warnings and "left out" in warnings, warnings
    # NaN colours and strengths and a lamp beyond what the image holds: named, never a NaN pixel.
    for name in ("NaNLamp", "BlindingLamp", "NaNColour"):
        assert name in warnings, (name, warnings)
    channels = read_exr_channels(tmp_path / "frame_1.exr")
    for channel, values in channels.items():
        assert np.isfinite(values).all(), channel
    assert channels["R"].std() > 0.01  # a picture, not a blank frame


def test_an_impossible_resolution_fails_the_frame_with_a_message(tmp_path):
    blend = make_blend(tmp_path, "enormous")
    run = harness.run_blender(render_args(blend, tmp_path / "frame_#"))
    run.assert_clean()
    assert run.returncode == 1
    assert "lower the resolution" in run.output, run.output[-3000:]
    assert not list(tmp_path.glob("frame_*"))


# The status line that starts each phase, and the text the cancelled render reports.
PHASES = [("export", "Exporting scene", "render cancelled while exporting the scene"),
          ("build", "Building scene", "render cancelled before building the scene"),
          ("bvh", "Building BVH", "render cancelled before building the BVH"),
          ("render", "Rendering 0%", "render cancelled")]


@pytest.fixture(scope="module")
def slow_blend(tmp_path_factory):
    return make_blend(tmp_path_factory.mktemp("slow"), "slow", 640, 360)


@pytest.mark.parametrize("phase, status, reported", PHASES, ids=[p[0] for p in PHASES])
def test_ctrl_c_at_every_phase_cancels_cleanly(slow_blend, tmp_path, phase, status, reported):
    # The session holds each phase until Ctrl-C (engine/session.py, MORPHO_DEBUG_PAUSE), so the
    # signal lands inside it on a loaded machine too.
    output, stopped_after = harness.interrupt_blender(render_args(slow_blend, tmp_path / "frame_#"), status,
                                                      env={"MORPHO_DEBUG_PAUSE": f"{phase}:60"})
    assert stopped_after is not None, f"phase {phase!r} never started:\n{output}"
    assert not any(marker in output for marker in harness.FAILURE_MARKERS), output
    assert f"Morpho: {reported}" in output, output[-3000:]
    assert "Done | Export" not in output
    assert stopped_after < 30, f"took {stopped_after:.1f} s to stop"
    assert not list(tmp_path.glob("frame_*"))
