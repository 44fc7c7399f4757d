"""Motion blur export and camera bad input through the real Blender (scripts/camera_cases.py):
the shutter times objects, deforming meshes and the camera are sampled at (Cycles' sync_motion),
the frame restored afterwards, and for each bad camera or shutter setting a clear warning in
Blender's report and a finite picture."""
import re

import numpy as np
import pytest

import harness


@pytest.fixture(scope="module")
def cases(tmp_path_factory):
    out = tmp_path_factory.mktemp("camera_cases")
    results, run = harness.run_script("camera_cases.py", out)
    sections = dict(re.findall(r"@@case (\w+)\n(.*?)@@end \1", run.output, re.S))
    for name, result in results.items():
        if name in sections:
            result["warnings"] = [line for line in sections[name].splitlines()
                                  if line.startswith("Warning: Morpho:")]
        if (out / f"{name}.npy").exists():
            result["image"] = np.load(out / f"{name}.npy")
    return results


def instance(result, prefix):
    (name,) = [n for n in result["instances"] if n.startswith(prefix)]
    return result["instances"][name]


def translations(keys, axis=0):
    return [np.array(k)[axis, 3] for k in keys]


def test_moving_objects_get_keys_at_the_shutter_times(cases):
    """Frame 3, shutter 0.5 centred: x = 2 frame is sampled at frames 2.75, 3, 3.25."""
    result = cases["export_center"]
    assert "error" not in result, result
    mover = instance(result, "Mover")
    assert translations(mover["motion"]) == pytest.approx([5.5, 6.0, 6.5])
    assert np.array(mover["matrix"])[0, 3] == pytest.approx(6.0)
    assert instance(result, "Still")["motion"] is None       # does not move: no keys (as Cycles)
    assert instance(result, "Opted")["motion"] is None       # its Motion Blur is off
    assert translations(result["camera_motion"], axis=2) == pytest.approx([2.75, 3.0, 3.25])
    assert result["shutter_curve"] == 256
    (blob,) = [shape for name, shape in result["mesh_motion"].items() if name.startswith("Blob")]
    assert blob is not None and blob[0] == 3 and blob[2] == 3   # deformation steps (3, V, 3)
    assert all(shape is None for name, shape in result["mesh_motion"].items() if not name.startswith("Blob"))
    assert result["frame_after"] == [3, 0.0] and result["warnings"] == []


def test_shutter_start_and_motion_steps(cases):
    """Shutter opening on frame 3: the scene is exported at the shutter's middle (3.25); 2
    motion steps give 5 keys."""
    result = cases["export_start"]
    mover = instance(result, "Mover")
    assert translations(mover["motion"]) == pytest.approx([6.0, 6.25, 6.5, 6.75, 7.0])
    assert np.array(mover["matrix"])[0, 3] == pytest.approx(6.5)
    assert translations(result["camera_motion"], axis=2) == pytest.approx([3.0, 3.25, 3.5])
    assert result["frame_after"] == [3, 0.0]


BAD_INPUT = {
    "bad_fstop_zero": "F-Stop 0 is not an aperture",
    "bad_focus_zero": "Focus Distance is 0, so nothing is in focus",
    "bad_focus_behind": "the focus object 'Behind' is behind the camera",
    "bad_shutter_zero": "the shutter never opens",
    "bad_shutter_long": "longer than a frame",
    "bad_topology": "(the topology changes): its deformation motion blur is off",
    "bad_empty_latitude": "the equirectangular latitude range is empty",
}


@pytest.mark.parametrize("case", BAD_INPUT)
def test_bad_camera_and_shutter_settings_warn_and_render(cases, case):
    result = cases[case]
    assert result["error"] is None, result["error"]
    assert any(BAD_INPUT[case] in w for w in result["warnings"]), result["warnings"]
    image = result["image"]
    assert np.isfinite(image).all() and image[..., :3].max() > 0.0
    assert result["frame_after"] == result["frame_before"]
