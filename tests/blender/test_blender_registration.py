"""The add-on registers cleanly (engine, settings, panels), unregisters without leftovers, and
without its compiled core still registers and fails renders with a clear message."""
import shutil

import pytest

import harness


@pytest.fixture(scope="module")
def registration(tmp_path_factory):
    results, _ = harness.run_script("registration.py", tmp_path_factory.mktemp("registration"))
    return results


def test_engine_and_settings_register(registration):
    assert "MORPHO" in registration["engines"]
    assert registration["settings"] == {"samples": 16, "max_depth": 8, "threads": 0}
    assert registration["spectral_settings"] == {"mode": "hybrid", "representation": "sampled",
                                                 "spectral_samples": 16, "lambda_min_nm": 380,
                                                 "lambda_max_nm": 780, "upsampling": "jakob_hanika"}
    assert len(registration["node_types"]) == 5


def test_standard_panels_show_for_morpho(registration):
    hidden = [name for name, shown in registration["required"].items() if shown is not True]
    assert hidden == [], f"panels not shown for Morpho: {hidden}"


def test_panels_of_unsupported_features_stay_hidden(registration):
    shown = [name for name, visible in registration["hidden"].items() if visible is True]
    assert shown == [], f"panels shown for Morpho although it ignores them: {shown}"


def test_unregister_leaves_nothing_behind(registration):
    after = registration["after_disable"]
    assert "MORPHO" not in after["engines"]
    assert after["compat_count"] == 0 and not after["scene_property"]
    assert after["other_properties"] == [False, False, False] and after["node_types"] == []
    assert "MORPHO" in registration["re_enabled"]


@pytest.fixture(scope="module")
def basic_blend(tmp_path_factory):
    path = tmp_path_factory.mktemp("blend") / "basic.blend"
    run = harness.run_blender(["--python-exit-code", "1", "--python",
                               harness.SCRIPTS / "make_scene.py", "--", path, "basic"])
    run.assert_clean()
    assert path.exists(), run.output
    return path


def test_missing_core_still_registers_and_fails_the_render_clearly(tmp_path, basic_blend):
    scripts = tmp_path / "scripts"
    shutil.copytree(harness.ADDON_SOURCE, scripts / "addons" / "morpho",
                    ignore=shutil.ignore_patterns("*.so", "__pycache__"))
    frame = tmp_path / "frame_#"
    run = harness.run_blender(["--addons", "morpho", basic_blend, "-E", "MORPHO", "-o", frame,
                               "-F", "PNG", "-f", "1"], user_scripts=scripts)
    run.assert_clean()
    (error,) = run.lines("Error: Morpho:")
    assert "compiled core (morpho_core) could not be loaded" in error and "make build" in error
    assert run.returncode == 1                  # Blender fails the frame on an ERROR report
    assert not list(tmp_path.glob("frame_*"))   # and writes no image


def test_panels_draw_only_properties_that_exist(registration):
    assert registration["drawn_panel_problems"] == []


def test_light_paths_panels_draw_what_cycles_draws(registration):
    """Render > Light Paths: Cycles' sub-panels with Cycles' property names, labels and order
    (its panels drawn by the same recorder; Volume left out: Morpho has no volumes), shown only
    for Morpho; the integrator in the parent panel, Max Depth only for the Whitted tracer, whose
    bounce and clamp settings are greyed out."""
    panels = registration["light_paths"]
    path, whitted, cycles = panels["PATH"], panels["WHITTED"], panels["CYCLES"]
    for morpho_name, cycles_name in (("max_bounces", "max_bounces"), ("clamping", "clamping")):
        mine = path[f"RENDER_PT_morpho_light_paths_{morpho_name}"]
        theirs = cycles[f"CYCLES_RENDER_PT_light_paths_{cycles_name}"]
        assert mine["props"] == [p for p in theirs["props"] if p[0] != "volume_bounces"]
        assert mine["parent"] == "RENDER_PT_morpho_light_paths" and mine["active"]
        assert not whitted[f"RENDER_PT_morpho_light_paths_{morpho_name}"]["active"]
    labels = [label for _, label in path["RENDER_PT_morpho_light_paths_max_bounces"]["props"]]
    assert labels == ["Total", "Diffuse", "Glossy", "Transmission", "Transparent"]
    assert path["RENDER_PT_morpho_light_paths"]["props"] == [["integrator", "Integrator"]]
    assert whitted["RENDER_PT_morpho_light_paths"]["props"] == [["integrator", "Integrator"],
                                                                ["max_depth", "Max Depth"]]
    assert path["RENDER_PT_morpho_light_paths"]["options"] == cycles["CYCLES_RENDER_PT_light_paths"]["options"]
    assert not any(panels["shown_for_cycles"].values())
    defaults = panels["defaults"]
    assert defaults.pop("integrator") == "PATH"
    assert defaults == pytest.approx(panels["cycles_defaults"])   # Cycles 3.4's defaults
