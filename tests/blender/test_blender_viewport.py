"""The Rendered viewport in the real Blender UI (under xvfb-run): it shows what F12 renders at
probe points (colour-managed alike: Standard view transform), in the camera view, free
perspective and orthographic navigation; edits appear (a material, rapid moves, a deleted
object) without re-exporting meshes; the render border, resizes, leaving Rendered, an engine
switch, loading a file and quitting while it renders neither crash nor leak render threads;
material previews render with Morpho. One Blender runs every case (tests/blender/scripts/
viewport_cases.py); its screenshots and F12 images stay in the test's temporary folder."""
import json
import math

import pytest

import harness

TOLERANCE = 0.05  # per channel, display-referred (0..1), as the issue asks
DIFFUSE = ("ground", "cube_top", "cube_front", "ball")


@pytest.fixture(scope="module")
def viewport(tmp_path_factory):
    out = tmp_path_factory.mktemp("viewport")
    scene, other = out / "scene.blend", out / "other.blend"
    built = harness.run_blender(["--python-exit-code", "1", "--python", harness.SCRIPTS / "viewport_scene.py",
                                 "--", scene, other])
    built.assert_clean()
    assert scene.exists() and other.exists(), built.output[-3000:]
    run = harness.run_blender_ui(["--addons", "morpho", scene, "--python", harness.SCRIPTS / "viewport_cases.py",
                                  "--", out, other])
    results_path = out / "results.json"
    assert results_path.exists(), f"no results (exit {run.returncode}):\n{run.output[-6000:]}"
    results = json.loads(results_path.read_text())
    results["run"] = run
    results["out"] = out
    return results


def case(viewport, name):
    assert viewport["error"] is None, viewport["error"]
    return viewport["cases"][name]


def assert_matches(viewport_colours, render_colours, probes):
    for probe in probes:
        assert probe in viewport_colours and probe in render_colours, probe
        difference = max(abs(a - b) for a, b in zip(viewport_colours[probe], render_colours[probe]))
        assert difference <= TOLERANCE, (probe, viewport_colours[probe], render_colours[probe])


def test_the_run_finished_and_blender_quit_cleanly_while_rendering(viewport):
    assert viewport["error"] is None, viewport["error"]
    assert viewport["done"]
    run = viewport["run"]
    assert run.returncode == 0, run.output[-4000:]
    run.assert_clean()
    assert case(viewport, "quit")["status"][-1]["wave_threads"] > 0  # it was rendering when it quit


def test_camera_view_shows_what_f12_renders(viewport):
    result = case(viewport, "camera_view")
    assert_matches(result["viewport"], result["render"], list(result["render"]))
    assert len(result["render"]) == 5
    x, y, width, height = result["region"]
    for w, h, divider, samples in result["pictures"]:  # every picture covers the region at its divider
        assert (w, h) == (math.ceil(width / divider), math.ceil(height / divider))
    assert result["pictures"][-1][2:] == [2, 16]  # pixel size 2, 16 viewport samples


def test_a_material_edit_appears_and_recompiles_only_that_material(viewport):
    before, after = case(viewport, "camera_view"), case(viewport, "material_edit")
    assert_matches(after["viewport"], after["render"], list(after["render"]))
    red, green = before["viewport"]["cube_top"], after["viewport"]["cube_top"]
    assert red[0] > red[1] and green[1] > green[0]
    assert after["edits"]["materials"] == 1
    assert after["edits"]["meshes"] == 0 and after["edits"]["instances"] == 0


def test_free_perspective_navigation_shows_what_f12_renders_from_the_view(viewport):
    result = case(viewport, "free_view")
    assert_matches(result["viewport"], result["render"], list(result["render"]))
    assert result["frames_built"] == 2  # the view changes kept the frame; the material edit built one


def test_orthographic_view_shows_the_diffuse_colours(viewport):
    result = case(viewport, "ortho_view")
    assert_matches(result["viewport"], result["render"], DIFFUSE)


def test_render_border_renders_only_its_inside(viewport):
    result = case(viewport, "border")
    inside, inside_full = result["inside"]
    assert max(abs(a - b) for a, b in zip(inside, inside_full)) <= TOLERANCE
    for outside, before in zip(result["outside"], result["outside_before"]):
        assert max(outside) - min(outside) < 0.004  # the viewport's grey background
        assert max(before) - min(before) > 0.02     # where the (bluish) world was rendered


def test_resizes_while_rendering_end_in_a_picture_of_the_new_size(viewport):
    result = case(viewport, "resize")
    width, height = result["region"]
    assert result["picture"] == [math.ceil(width / 2), math.ceil(height / 2), 2]


def test_rapid_edits_move_instances_without_mesh_exports_or_memory_growth(viewport):
    result = case(viewport, "rapid_edits")
    assert_matches(result["viewport"], result["render"], list(result["render"]))
    assert result["moves"] >= 1 and result["mesh_exports"] == 0
    before, after = result["rss"]
    assert after <= before * 1.05


def test_light_world_and_geometry_edits_touch_only_themselves(viewport):
    edits = case(viewport, "touched")["edits"]
    changed = {name: {kind for kind, count in e.items() if count} for name, e in edits.items()}
    assert changed["light"] == {"lights"}
    assert changed["world"] == {"world"}
    assert changed["geometry"] == {"meshes"} and edits["geometry"]["meshes"] == 1  # the cube's mesh alone


def test_a_deleted_object_disappears(viewport):
    result = case(viewport, "deleted")
    assert result["removed"] >= 1
    assert_matches(result["viewport"], result["render"], ["ball"])


def test_leaving_rendered_switching_engine_and_loading_a_file_stop_the_render_threads(viewport):
    stops = [case(viewport, name)["status"][-1] for name in ("cancel", "engine_switch_away", "load_file_stopped")]
    for status in stops:
        assert status["wave_threads"] == 0 and status["sessions"] == 0
    assert len({status["threads"] for status in stops}) == 1  # no thread left behind, each time
    back = case(viewport, "engine_switch_back")
    assert back["status"][-1]["sessions"] == 1
    cube = back["viewport"]["cube_top"]  # the edit made as the engine started shows
    assert cube[2] > cube[0] + 0.2
    loaded = case(viewport, "load_file_rendered")
    assert "Second" in loaded["objects"] and loaded["status"][-1]["sessions"] == 1


def test_material_previews_render_with_morpho(viewport):
    result = case(viewport, "preview")
    previews = [call for call in result["calls"] if call["preview"]]
    assert previews and not any(call["errors"] for call in previews)
    assert min(result["icon"]) > 0.02  # a shaded, reflecting sphere, not a flat icon
