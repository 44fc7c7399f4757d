"""The incremental edit entry points check what add_* checks (docs/ROBUSTNESS.md): an unknown or
misspelt key is rejected naming the key, a value out of range names its range, and a rejected
edit changes nothing, so a RenderSession drawing the scene renders on as before. What main's
later features carry survives edits: the Vector pass's motion_pass keys, the Principled lobes'
element kinds, and region-sized results (a farm tile's render of an edited scene, the viewport's
render border through the session)."""
import numpy as np
import pytest

import morpho_core
from test_render_session_parity import (RED, SETTINGS, build, fresh, pinhole, session_of,  # noqa: F401
                                        translation, wait_complete)

PRINCIPLED = {"elements": [
    {"type": "principled_diffuse", "color": [0.7, 0.4, 0.2], "roughness": 0.6, "weight": 0.7},
    {"type": "sheen", "color": [0.3, 0.3, 0.3], "weight": 0.2},
    {"type": "clearcoat", "color": [1, 1, 1], "roughness": 0.1, "weight": 0.1},
    {"type": "translucent", "color": [0.5, 0.6, 0.7], "weight": 0.2},
]}


def rejected(call, *names):
    """call() raises ValueError whose message names every one of `names`."""
    with pytest.raises(ValueError) as error:
        call()
    for name in names:
        assert name in str(error.value), (name, str(error.value))


def test_edits_reject_what_add_rejects_naming_the_key_and_change_nothing(session_of):
    scene, ids = build()
    session = session_of(scene)
    before = wait_complete(session, 0)
    tile, mesh, material = ids["tile"], ids["tile_mesh"], ids["tile_material"]
    # Instances: the ranges and shapes add_instance checks.
    rejected(lambda: scene.update_instance(tile, mesh, np.eye(4), [material], terminator_offset=2.0),
             "update_instance", "terminator_offset")
    rejected(lambda: scene.update_instance(tile, mesh, np.eye(4), [material], motion_pass=[np.eye(4)] * 3),
             "motion_pass")
    rejected(lambda: scene.set_instance_transform(tile, np.eye(4), motion_pass=[np.eye(4)]), "motion_pass")
    rejected(lambda: scene.set_instance_transform(tile, np.eye(4), motion=[np.eye(4)] * 200), "motion")
    rejected(lambda: scene.set_instance_transform(tile, np.eye(3)), "set_instance_transform", "matrix")
    rejected(lambda: scene.update_instance(tile, 99, np.eye(4)), "mesh id 99")
    # Materials, lights, world, camera: the validating readers, misspelt keys included.
    rejected(lambda: scene.replace_material(material, {"elements": [{"type": "diffuse", "colour": [1, 0, 0]}]}),
             "'colour'", "color")
    rejected(lambda: scene.replace_material(material, {"elements": [{"type": "glossy", "roughness": 3.0}]}),
             "'roughness'")
    rejected(lambda: scene.replace_light(0, {"type": "SUN", "matrix": np.eye(4), "strenght": 2.0}), "'strenght'")
    rejected(lambda: scene.replace_light(0, {"type": "SUN", "matrix": np.eye(4), "strength": float("nan")}),
             "'strength'")
    rejected(lambda: scene.set_world({"color": [0.2, 0.2, 0.2], "strenght": 1.0}), "'strenght'")
    rejected(lambda: scene.set_camera(dict(pinhole(), lens=-1.0)), "lens")
    rejected(lambda: scene.set_camera(dict(pinhole(), motion_pass=[np.eye(4)])), "motion_pass")
    rejected(lambda: scene.replace_mesh(mesh, "tile", np.zeros((3, 3), np.float32), np.array([[0, 1, 5]], np.uint32)),
             "index")
    with pytest.raises(ValueError, match="render settings.*'sampels'"):
        session.set_settings(dict(SETTINGS, sampels=4))
    # Nothing of that changed the scene: the session renders on, exactly as before.
    assert session.status()["state"] in ("rendering", "complete")
    after = wait_complete(session, session.status()["scene_version"])
    assert np.array_equal(after, before)
    assert np.array_equal(after, fresh())


def test_a_nan_driven_move_skips_the_object_with_a_warning_as_a_fresh_scene():
    scene, ids = build()
    scene.render(dict(SETTINGS, samples=1))
    broken = np.full((4, 4), np.nan)
    scene.set_instance_transform(ids["tile"], broken)  # accepted, as add_instance accepts it
    assert any("'Tile'" in w and "skipped" in w for w in scene.warnings())
    settings = dict(SETTINGS, rows_bottom_up=True)
    assert np.array_equal(scene.render(settings)["combined"], fresh(tile_matrix=broken))
    scene.set_instance_transform(ids["tile"], translation(0.2, 0.1, 0.8))
    assert not any("skipped" in w for w in scene.warnings())


def vector_pass(scene):
    return scene.render({"samples": 1, "passes": ["Vector"], "filter_width": 0.0})["passes"]["Vector"]


def test_vector_pass_keys_survive_moves_and_updates():
    scene, ids = build()
    step = [translation(0.0, 0.1, 0.8), translation(0.4, 0.1, 0.8)]
    assert not vector_pass(scene).any()  # prepared, still
    scene.set_instance_transform(ids["tile"], translation(0.2, 0.1, 0.8), motion_pass=step)
    moving = vector_pass(scene)
    expected, _ = build(tile_matrix=translation(0.2, 0.1, 0.8), tile_motion_pass=step)
    assert moving.any() and np.array_equal(moving, vector_pass(expected))
    # The tile moves 0.4 units along +x per two frames: its pixels read a negative x motion.
    assert moving[..., 0].min() < -0.5
    # update_instance keeps them when given, drops them when not (a still object again).
    scene.update_instance(ids["tile"], ids["tile_mesh"], translation(0.2, 0.1, 0.8), [ids["tile_material"]],
                          name="Tile", motion_pass=step)
    assert np.array_equal(vector_pass(scene), moving)
    scene.set_instance_transform(ids["tile"], translation(0.2, 0.1, 0.8))
    assert not vector_pass(scene).any()


def test_principled_element_kinds_are_editable_as_a_fresh_scene(session_of):
    scene, ids = build()
    session = session_of(scene)
    wait_complete(session, 0)
    scene.replace_material(ids["tile_material"], PRINCIPLED)
    edited = wait_complete(session, session.status()["scene_version"])
    assert np.array_equal(edited, fresh(tile_material=PRINCIPLED))
    assert not np.array_equal(edited, fresh())
    # Back to the plain diffuse: the Principled tables go, the picture is the first one again.
    scene.replace_material(ids["tile_material"], RED)
    assert np.array_equal(wait_complete(session, session.status()["scene_version"]), fresh())


def test_a_region_render_of_an_edited_scene_is_region_sized_and_a_crop_of_the_whole():
    scene, ids = build()
    scene.render(dict(SETTINGS, samples=1))
    scene.set_instance_transform(ids["tile"], translation(-0.3, 0.2, 0.8))
    scene.replace_material(ids["tile_material"], PRINCIPLED)
    whole = scene.render(SETTINGS)["combined"]
    region = [8, 5, 31, 22]
    tile = scene.render(dict(SETTINGS, region=region))
    assert tile["region"] == region
    assert tile["combined"].shape == (17, 23, 4)
    assert np.abs(tile["combined"] - whole[5:22, 8:31]).max() <= 1e-5


def test_the_session_render_border_shows_the_final_renders_region(session_of):
    scene, _ = build()
    region = [8, 5, 31, 22]
    session = session_of(scene, dict(SETTINGS, region=region))
    picture = wait_complete(session, 0)  # the whole view, rows bottom-up; only the border rendered
    assert picture.shape == (30, 40, 4)
    session.stop()
    expected = scene.render(dict(SETTINGS, region=region, rows_bottom_up=True))
    assert expected["region"] == region
    # Rows bottom-up: frame rows 5..22 from the top are picture rows 30-22..30-5.
    inside = picture[30 - 22:30 - 5, 8:31]
    assert np.abs(inside - expected["combined"]).max() <= 1e-5
    outside = picture.copy()
    outside[30 - 22:30 - 5, 8:31] = 0.0
    assert not outside.any()
