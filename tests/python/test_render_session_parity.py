"""Incremental edits render what a fresh scene renders, for everything a final export carries:
an HDR world map (its importance-sampling table rebuilt when the world or its map resolution
changes), a camera with depth of field or a panoramic projection (set through the viewport's
view path, which keeps the shading frame), object and camera motion keys (added, changed and
taken away again), transparent elements, light passes and AO. Each edited picture must equal,
bit for bit, a scene built from scratch with the edited description and rendered with the same
settings; the session's complete picture equals Scene.render (test_render_session.py)."""
import subprocess

import numpy as np
import pytest

import morpho_core
from test_render_textured_paths import world  # the add-on's export modules, on sys.path there
from test_shader_compiler import RGBA, SHADER, VALUE, VECTOR, link, node

TRIANGLES = np.array([[0, 1, 2], [0, 2, 3]], dtype=np.uint32)
SETTINGS = {"samples": 6, "threads": 2, "max_bounces": 3, "world_map_resolution": 64}
UNIFORM = {"color": [0.2, 0.2, 0.25], "strength": 1.0}
GREY = {"elements": [{"type": "diffuse", "color": [0.5, 0.5, 0.5]}]}
RED = {"elements": [{"type": "diffuse", "color": [0.8, 0.2, 0.1]}]}
CARD = {"elements": [{"type": "diffuse", "color": [0.6, 0.5, 0.4], "weight": 0.5},
                     {"type": "transparent", "color": [1, 1, 1], "weight": 0.5}]}
SUN = {"type": "SUN", "matrix": np.eye(4), "strength": 1.5}


def square(half, z=0.0):
    return np.array([[-half, -half, z], [half, -half, z], [half, half, z], [-half, half, z]], dtype=np.float32)


def translation(x, y, z):
    m = np.eye(4)
    m[:3, 3] = (x, y, z)
    return m


def pinhole(**extra):
    matrix = translation(0.3, -0.2, 5.0)
    return dict({"type": "PERSP", "matrix": matrix, "lens": 40.0, "resolution_x": 40, "resolution_y": 30,
                 "clip_start": 0.1, "clip_end": 100.0}, **extra)


DOF = dict(use_dof=True, focus_distance=4.5, aperture_fstop=0.8, aperture_blades=6, aperture_rotation=0.3)
FISHEYE = dict(type="PANO", panorama_type="FISHEYE_EQUISOLID", fisheye_fov=3.0, fisheye_lens=8.0)


def sky_world(tmp_path, name, spot):
    """An Environment Texture world on a real EXR: a dim sky with a small, very bright patch at
    pixel `spot` (x, y) of a 64 x 32 latitude-longitude map."""
    path = tmp_path / f"{name}.exr"
    subprocess.run(["oiiotool", "--pattern", "constant:color=0.3,0.4,0.6", "64x32", "3",
                    "--fill:color=300,250,200", f"3x2+{spot[0]}+{spot[1]}", "-d", "float", "-o", str(path)],
                   check=True, capture_output=True)
    env = node("TEX_ENVIRONMENT", {"Vector": (VECTOR, (0, 0, 0))}, {"Color": RGBA},
               {"image": {"name": name, "path": str(path), "colorspace": "Linear", "alpha": "STRAIGHT"},
                "interpolation": "Linear", "projection": "EQUIRECTANGULAR"})
    background = node("BACKGROUND", {"Color": (RGBA, link("Env", "Color")), "Strength": (VALUE, 1.0)},
                      {"Background": SHADER})
    graph = {"output": "World Output", "nodes": {
        "Env": env, "Background": background,
        "World Output": node("OUTPUT_WORLD", {"Surface": (SHADER, link("Background", "Background"))})}}
    desc, warnings = world.world_from_graph(name, graph)
    assert warnings == [] and "program" in desc
    return desc


def build(world_desc=UNIFORM, camera_desc=None, tile_material=RED, tile_matrix=None, tile_motion=None,
          tile_motion_pass=None):
    """The test scene from its description: a ground, a tile above it, a sun, a world, a camera.
    Returns (scene, ids) with the ids the edits need."""
    scene = morpho_core.Scene()
    grey = scene.add_material(GREY)
    tile_material_id = scene.add_material(tile_material)
    ground = scene.add_mesh("ground", square(4.0), TRIANGLES)
    tile_mesh = scene.add_mesh("tile", square(0.7), TRIANGLES)
    scene.add_instance(ground, np.eye(4), [grey], name="Ground")
    tile = scene.add_instance(tile_mesh, translation(0.2, 0.1, 0.8) if tile_matrix is None else tile_matrix,
                              [tile_material_id], name="Tile", motion=tile_motion, motion_pass=tile_motion_pass)
    tilted = np.eye(4)
    tilted[1:3, 1:3] = [[np.cos(0.6), -np.sin(0.6)], [np.sin(0.6), np.cos(0.6)]]
    scene.add_light(dict(SUN, matrix=tilted))
    scene.set_world(world_desc)
    scene.set_camera(camera_desc or pinhole())
    return scene, {"tile": tile, "tile_mesh": tile_mesh, "tile_material": tile_material_id}


def fresh(settings=SETTINGS, **description):
    scene, _ = build(**description)
    return scene.render(dict(settings, rows_bottom_up=True))["combined"]


def wait_complete(session, scene_version):
    import time

    deadline = time.monotonic() + 120.0
    while time.monotonic() < deadline:
        picture = session.picture(0)
        if picture is not None and picture["complete"] and picture["scene_version"] >= scene_version:
            return picture["pixels"]
        time.sleep(0.005)
    raise AssertionError("no complete picture")


@pytest.fixture
def session_of():
    sessions = []

    def start(scene, settings=SETTINGS):
        session = morpho_core.RenderSession(scene, settings, start_resolution=8)
        session.start()
        sessions.append(session)
        return session

    yield start
    for session in sessions:
        session.stop()


def test_a_world_edit_with_an_hdr_map_renders_as_a_fresh_scene(tmp_path, session_of):
    scene, _ = build()
    session = session_of(scene)
    wait_complete(session, 0)
    sky = sky_world(tmp_path, "Sky", (10, 6))
    scene.set_world(sky)  # pauses the session; the next pictures show the new world
    picture = wait_complete(session, session.status()["scene_version"])
    expected = fresh(world_desc=sky)
    assert np.array_equal(picture, expected)
    # The importance table is part of what must be rebuilt: without it the picture differs.
    assert not np.array_equal(expected, fresh(dict(SETTINGS, world_map_resolution=0), world_desc=sky))

    # Another map (the bright patch elsewhere), then another map resolution.
    other = sky_world(tmp_path, "Other", (40, 20))
    scene.set_world(other)
    assert np.array_equal(wait_complete(session, session.status()["scene_version"]), fresh(world_desc=other))
    finer = dict(SETTINGS, world_map_resolution=128)
    version = session.set_settings(finer, start_resolution=8)
    assert np.array_equal(wait_complete(session, version), fresh(finer, world_desc=other))


def test_a_camera_edit_with_depth_of_field_renders_as_a_fresh_scene(tmp_path, session_of):
    sky = sky_world(tmp_path, "Sky", (10, 6))
    scene, _ = build(world_desc=sky)
    session = session_of(scene)
    sharp = wait_complete(session, 0)
    assert np.array_equal(sharp, fresh(world_desc=sky))

    # The viewport's camera path: a view change keeps the shading frame (BVH, lights, world map).
    dof = pinhole(**DOF)
    blurred = wait_complete(session, session.set_camera(dof))
    assert np.array_equal(blurred, fresh(world_desc=sky, camera_desc=dof))
    assert not np.array_equal(blurred, sharp)

    # A panoramic camera with a lens, as a scene edit.
    fisheye = pinhole(**DOF, **FISHEYE)
    scene.set_camera(fisheye)
    picture = wait_complete(session, session.status()["scene_version"])
    assert np.array_equal(picture, fresh(world_desc=sky, camera_desc=fisheye))


def test_motion_key_edits_render_as_a_fresh_scene(session_of):
    scene, ids = build()
    session = session_of(scene)
    wait_complete(session, 0)
    keys = np.stack([translation(0.2 + 0.4 * t, 0.1, 0.8) for t in (0.0, 0.5, 1.0)])
    camera_keys = np.stack([translation(0.3 + 0.1 * t, -0.2, 5.0) for t in (0.0, 1.0)])
    moving_camera = pinhole(motion=camera_keys)

    # Object and camera motion added by edits: camera samples start to carry a time.
    session.begin_edit()
    scene.update_instance(ids["tile"], ids["tile_mesh"], translation(0.4, 0.1, 0.8), [ids["tile_material"]],
                          name="Tile", motion=keys)
    scene.set_camera(moving_camera)
    blurred = wait_complete(session, session.end_edit())
    assert np.array_equal(blurred, fresh(camera_desc=moving_camera, tile_matrix=translation(0.4, 0.1, 0.8),
                                         tile_motion=keys))

    # A move that takes the motion away (and a still camera): static again, as a fresh scene.
    session.begin_edit()
    scene.set_instance_transform(ids["tile"], translation(-0.5, 0.3, 0.8))
    scene.set_camera(pinhole())
    still = wait_complete(session, session.end_edit())
    assert np.array_equal(still, fresh(tile_matrix=translation(-0.5, 0.3, 0.8)))
    assert not np.array_equal(still, blurred)

    # A move with new keys (the viewport's moved_instances edit of a blurred object).
    scene.set_instance_transform(ids["tile"], translation(0.4, 0.1, 0.8), motion=keys)
    picture = wait_complete(session, session.status()["scene_version"])
    assert np.array_equal(picture, fresh(tile_matrix=translation(0.4, 0.1, 0.8), tile_motion=keys))


def test_transparent_elements_and_light_passes_after_edits_render_as_a_fresh_scene(tmp_path):
    passes = {"passes": ["DiffDir", "DiffInd", "DiffCol", "TransDir", "Emit", "Env", "AO"], "ao_distance": 0.5,
              "transparent_max_bounces": 4}
    settings = dict(SETTINGS, **passes, rows_bottom_up=True)
    sky = sky_world(tmp_path, "Sky", (10, 6))
    scene, ids = build()
    scene.render(settings)  # prepared: what follows are edits of a built scene
    scene.replace_material(ids["tile_material"], CARD)
    scene.set_world(sky)
    edited = scene.render(settings)
    expected, _ = build(world_desc=sky, tile_material=CARD)
    expected = expected.render(settings)
    assert np.array_equal(edited["combined"], expected["combined"])
    assert set(edited["passes"]) == set(expected["passes"]) and "AO" in edited["passes"]
    for name, pixels in expected["passes"].items():
        assert np.array_equal(edited["passes"][name], pixels), name
    # The card lets the ground through: its alpha-like mix shows in the picture.
    opaque, _ = build(world_desc=sky)
    assert not np.array_equal(opaque.render(settings)["combined"], edited["combined"])
