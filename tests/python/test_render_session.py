"""morpho_core.RenderSession and the scene edits through the bindings, as the viewport drives
them: a complete picture equals Scene.render, an edit shows in the next picture without
rebuilding what it did not touch, many edits neither leak memory nor threads, huge and bad
views neither crash nor hang; and the add-on's scene writer (engine/scene_writer.py) keeps a
core scene equal to a fresh build of the edited scene."""
import os
import pathlib
import sys
import time

import numpy as np
import pytest

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[2] / "python_addon"))
from morpho.engine.builder import build_scene  # noqa: E402
from morpho.engine.scene_writer import CoreSceneWriter  # noqa: E402
from morpho.export.caches.edits import SceneEdits, same  # noqa: E402
from morpho.export.scene_data import InstanceData, MeshData, SceneData  # noqa: E402

morpho_core = pytest.importorskip("morpho_core")

TRIANGLES = np.array([[0, 1, 2], [0, 2, 3]], dtype=np.uint32)


def square(half, z=0.0):
    return np.array([[-half, -half, z], [half, -half, z], [half, half, z], [-half, half, z]], dtype=np.float32)


def diffuse(rgb):
    return {"elements": [{"type": "diffuse", "color": list(rgb)}]}


def camera(width=64, height=48):
    matrix = np.eye(4)
    matrix[2, 3] = 4.0
    return {"type": "PERSP", "matrix": matrix, "lens": 50.0, "resolution_x": width, "resolution_y": height}


SUN = {"type": "SUN", "matrix": np.eye(4), "strength": 2.0}  # straight down: lambert = albedo * 2 / pi


def lit_plane(width=64, height=48):
    scene = morpho_core.Scene()
    material = scene.add_material(diffuse([0.5, 0.5, 0.5]))
    mesh = scene.add_mesh("plane", square(3.0), TRIANGLES)
    instance = scene.add_instance(mesh, np.eye(4), [material])
    scene.add_light(SUN)
    scene.set_world({"color": [0, 0, 0], "strength": 1.0})
    scene.set_camera(camera(width, height))
    return scene, material, mesh, instance


def wait_for(predicate, seconds=60.0):
    deadline = time.monotonic() + seconds
    while time.monotonic() < deadline:
        value = predicate()
        if value:
            return value
        time.sleep(0.002)
    raise AssertionError("timed out")


def next_picture(session, newer_than=0, scene_version=0, complete=False):
    def ready():
        picture = session.picture(newer_than)
        if picture is not None and picture["scene_version"] >= scene_version and (picture["complete"] or not complete):
            return picture
        return None
    return wait_for(ready)


def centre(picture):
    return picture["pixels"][picture["height"] // 2, picture["width"] // 2]


def test_a_complete_picture_is_the_final_render():
    scene, *_ = lit_plane()
    settings = {"samples": 5, "threads": 2}
    session = morpho_core.RenderSession(scene, settings, start_resolution=16)
    session.start()
    picture = next_picture(session, complete=True)
    session.stop()
    assert picture["samples"] == 5 and picture["divider"] == 1
    assert not picture["pixels"].flags.writeable
    timings = picture["timings"]  # the latency decomposition bench/viewport_stages.py reads
    assert timings["requested_at"] <= timings["restart_at"] <= picture["published_at"]
    assert timings["frame_built"] and timings["waves"] >= 4 and timings["wave_seconds"] > 0.0
    reference = scene.render(dict(settings, rows_bottom_up=True))["combined"]
    assert np.array_equal(picture["pixels"], reference)
    assert centre(picture)[0] == pytest.approx(0.5 * 2.0 / np.pi, abs=1e-5)


def test_edits_pause_the_session_and_show_in_the_next_picture():
    scene, material, mesh, instance = lit_plane()
    session = morpho_core.RenderSession(scene, {"samples": 1 << 20}, start_resolution=16)
    session.start()
    picture = next_picture(session)
    builds = scene.counts()["mesh_bvh_builds"]

    scene.replace_material(material, diffuse([0.8, 0.2, 0.2]))  # pauses and resumes by itself
    version = session.status()["scene_version"]
    picture = next_picture(session, picture["version"], version)
    assert centre(picture)[:3] == pytest.approx(np.array([0.8, 0.2, 0.2]) * 2.0 / np.pi, abs=1e-4)

    moved = np.eye(4)
    moved[0, 3] = 50.0
    scene.set_instance_transform(instance, moved)
    picture = next_picture(session, picture["version"], session.status()["scene_version"])
    assert centre(picture)[0] == 0.0
    assert scene.counts()["mesh_bvh_builds"] == builds  # a move rebuilds no mesh BVH

    scene.replace_mesh(mesh, "bigger", square(100.0), TRIANGLES)
    scene.set_instance_transform(instance, np.eye(4))
    picture = next_picture(session, picture["version"], session.status()["scene_version"])
    assert centre(picture)[0] > 0.0
    assert scene.counts()["mesh_bvh_builds"] == builds  # one static user: re-flattened, no mesh BVH

    # A batch: one pause, one restart.
    session.begin_edit()
    scene.remove_light(0)
    scene.set_world({"color": [0.25, 0.25, 0.25], "strength": 1.0})
    version = session.end_edit()
    picture = next_picture(session, picture["version"], version)
    # albedo x uniform world; the path tracer's few samples per pixel are noisy: the picture's
    # mean, within 4 standard errors
    red = picture["pixels"][..., 0]
    assert red.mean() == pytest.approx(0.8 * 0.25, abs=4.0 * red.std() / np.sqrt(red.size) + 1e-4)
    session.stop()
    assert session.status()["state"] == "stopped"


def test_misuse_is_a_clear_error():
    scene, *_ = lit_plane()
    session = morpho_core.RenderSession(scene)
    # Against the scene's concurrency contract (docs/ROBUSTNESS.md): RuntimeError, as an edit
    # during Scene.render.
    with pytest.raises(RuntimeError, match="already rendered"):
        morpho_core.RenderSession(scene)
    with pytest.raises(RuntimeError, match="RenderSession"):
        scene.render({"samples": 1})
    with pytest.raises(ValueError, match="end_edit"):
        session.end_edit()
    with pytest.raises(ValueError, match="pixel_size"):
        morpho_core.RenderSession(morpho_core.Scene(), pixel_size=0)
    session.start()
    with pytest.raises(ValueError, match="resolution"):  # a zero-size view is refused...
        scene.set_camera(camera(0, 10))
    next_picture(session)  # ...and the session renders on with the old one
    session.stop()
    assert scene.render({"samples": 1})["combined"].shape == (48, 64, 4)  # free again


def _rss_bytes():
    with open("/proc/self/status") as status:
        for line in status:
            if line.startswith("VmRSS:"):
                return int(line.split()[1]) * 1024
    raise AssertionError("no VmRSS")


def _threads():
    return len(os.listdir("/proc/self/task"))


def test_many_edits_grow_no_memory_and_leave_no_threads():
    scene, material, mesh, instance = lit_plane(320, 240)
    scene.render({"samples": 1})  # TBB's shared workers exist before the count
    threads = _threads()
    session = morpho_core.RenderSession(scene, {"samples": 1 << 20}, start_resolution=32)
    session.start()
    next_picture(session)

    def edits(count, phase):
        for i in range(count):
            moved = np.eye(4)
            moved[0, 3] = 0.01 * (i % 7)
            scene.set_instance_transform(instance, moved)
            scene.replace_material(material, {"elements": [
                {"type": "diffuse", "spectrum": {"kind": "gaussian", "center_nm": 450 + i % 100, "width_nm": 40,
                                                 "height": 0.5}}]})
            if i % 10 == 0:
                scene.replace_mesh(mesh, "plane", square(3.0 + 0.01 * i), TRIANGLES)
    edits(50, 0)  # warm up: allocator pools, films of every level
    rss = _rss_bytes()
    edits(200, 1)
    next_picture(session, 0, session.status()["scene_version"])
    assert _rss_bytes() <= rss * 1.05
    assert scene.counts()["spectra"] == 1  # one material's spectrum, not one per edit
    session.stop()
    assert _threads() == threads


def test_an_8k_view_starts_coarse_and_stops_promptly():
    scene, *_ = lit_plane(7680, 4320)
    session = morpho_core.RenderSession(scene, {"samples": 64}, start_resolution=64)
    session.start()
    picture = next_picture(session)
    assert picture["divider"] >= 64 and picture["width"] * picture["height"] <= 64 * 64 * 4
    start = time.monotonic()
    session.stop()
    assert time.monotonic() - start < 30.0  # a wave in flight stops at its tiles' next row
    assert session.status()["state"] == "stopped"


def _scene_data():
    data = SceneData()
    data.meshes["ground"] = MeshData("ground", square(4.0), TRIANGLES)
    data.meshes["tile"] = MeshData("tile", square(0.5), TRIANGLES)
    data.materials["Grey"] = {"name": "Grey", "elements": [{"type": "diffuse", "color": [0.5, 0.5, 0.5]}]}
    data.materials["Red"] = {"name": "Red", "elements": [{"type": "diffuse", "color": [0.9, 0.1, 0.1]}]}
    lifted = np.eye(4)
    lifted[:3, 3] = (1.0, 1.0, 0.5)
    data.instances = [InstanceData("ground", np.eye(4), ["Grey"]), InstanceData("tile", lifted, ["Red"], object_id=2)]
    tilted = np.eye(4)
    tilted[1:3, 1:3] = [[np.cos(0.5), -np.sin(0.5)], [np.sin(0.5), np.cos(0.5)]]
    data.lights = [dict(SUN, matrix=tilted, name="Sun"), {"type": "POINT", "matrix": lifted, "energy": 30.0, "name": "Lamp"}]
    data.world = {"color": [0.05, 0.05, 0.05], "strength": 1.0}
    data.camera = camera(40, 30)
    return data


def test_the_writer_keeps_an_edited_scene_equal_to_a_fresh_build():
    data = _scene_data()
    writer = CoreSceneWriter(morpho_core)
    writer.apply(SceneEdits(meshes=dict(data.meshes), materials=dict(data.materials),
                            instances={("ground",): data.instances[0], ("tile",): data.instances[1]},
                            lights={("Sun",): data.lights[0], ("Lamp",): data.lights[1]},
                            world=data.world, camera=data.camera))
    settings = {"samples": 2, "threads": 2}
    writer.scene.render(settings)
    moved = np.eye(4)
    moved[:3, 3] = (-1.0, 0.5, 0.7)
    red = {"name": "Red", "elements": [{"type": "diffuse", "color": [0.2, 0.3, 0.9]}]}
    tile = InstanceData("tile", moved, ["Red"], object_id=2)
    writer.apply(SceneEdits(moved_instances={("tile",): tile}, materials={"Red": red},
                            removed_lights=[("Sun",)], world={"color": [0.1, 0.1, 0.1], "strength": 1.0}))
    edited = writer.scene.render(settings)["combined"]

    data.instances[1].matrix = moved
    data.materials["Red"] = red
    data.lights = data.lights[1:]
    data.world = {"color": [0.1, 0.1, 0.1], "strength": 1.0}
    fresh = build_scene(morpho_core, data).render(settings)["combined"]
    assert np.array_equal(edited, fresh)

    # Removing the tile (and its then unused mesh) leaves the ground alone.
    writer.apply(SceneEdits(removed_instances=[("tile",)], removed_meshes=["tile"]))
    assert writer.scene.counts()["instances"] == 1 and writer.scene.counts()["meshes"] == 1


def test_same_compares_plain_descriptions():
    assert same({"a": [1.0, np.eye(2)]}, {"a": [1.0, np.eye(2)]})
    assert not same({"a": [1.0, np.eye(2)]}, {"a": [1.0, np.zeros((2, 2))]})
    assert not same({"a": 1}, {"a": 1.0}) and not same([1, 2], [1, 2, 3]) and not same({"a": 1}, {"b": 1})


def test_viewport_pixel_size_grows_until_the_picture_fits():
    from morpho.engine.memory import BYTES_PER_PIXEL, viewport_pixel_size

    assert viewport_pixel_size(1280, 720, 1, 16384, available=2**34) == (1, None)
    # An 8K view with memory for a quarter of its pixels: pixel size 2, and a warning.
    size, warning = viewport_pixel_size(7680, 4320, 1, 16384, available=7680 * 4320 * BYTES_PER_PIXEL // 3)
    assert size == 2 and "7680x4320" in warning and "pixel size 2" in warning
    size, warning = viewport_pixel_size(20000, 100, 1, 16384, available=2**34)  # wider than a GPU texture
    assert size == 2 and warning


def test_viewport_settings_are_the_final_renders_with_viewport_samples_and_border():
    from types import SimpleNamespace

    from morpho.export import settings

    morpho = SimpleNamespace(samples=64, preview_samples=8, max_depth=3, threads=0, seed=1, mode="hybrid",
                             representation="sampled", spectral_samples=16, fourier_terms=8, max_spikes=16,
                             lambda_min_nm=380, lambda_max_nm=780, upsampling="jakob_hanika", spectral_exr="//s.exr",
                             integrator="PATH", max_bounces=5, diffuse_bounces=2, glossy_bounces=3,
                             transmission_bounces=7, transparent_max_bounces=4, sample_clamp_direct=2.0,
                             sample_clamp_indirect=3.0, filter_width=1.5, use_animated_seed=True,
                             spectral_exr_content="complete")
    render = SimpleNamespace(threads=2, film_transparent=True)
    world = SimpleNamespace(cycles=SimpleNamespace(sampling_method="MANUAL", sample_map_resolution=256))
    viewport = settings.viewport_render_settings(morpho, render, [1, 2, 3, 4], frame=7, world=world)
    final = settings.render_settings(morpho, render, frame=7)
    final["world_map_resolution"] = settings.world_map_resolution(world)  # as export_scene adds it
    assert viewport["world_map_resolution"] == 256  # the world's importance map, as F12's
    assert viewport["frame"] == 7 and viewport["filter_width"] == 1.5
    assert viewport["samples"] == 8 and final["samples"] == 64
    assert viewport["region"] == [1, 2, 3, 4] and "spectral_exr" not in viewport
    assert {k: v for k, v in viewport.items() if k not in ("samples", "region")} == \
        {k: v for k, v in final.items() if k not in ("samples", "spectral_exr")}
    # The viewport path-traces as F12 does, with the same light paths.
    assert viewport["integrator"] == "path" and viewport["max_bounces"] == 5 and viewport["sample_clamp_indirect"] == 3.0
    assert settings.viewport_pixel_size("AUTO", 2.0) == 2 and settings.viewport_pixel_size("4", 1.0) == 4


def test_wait_picture_returns_the_first_picture_of_an_edit_or_times_out():
    scene, material, *_ = lit_plane()
    session = morpho_core.RenderSession(scene, {"samples": 1 << 20}, start_resolution=16)
    session.start()
    session.begin_edit()
    assert session.wait_picture(1, 0.05) is None  # paused: nothing shows version 1 yet
    scene.replace_material(material, diffuse([0.1, 0.9, 0.1]))
    version = session.end_edit()
    picture = session.wait_picture(version, 30.0)
    assert picture is not None and picture["scene_version"] >= version
    assert centre(picture)[1] == pytest.approx(0.9 * 2.0 / np.pi, abs=1e-4)
    session.stop()


def test_set_camera_is_a_view_change_that_keeps_the_frame():
    scene, *_ = lit_plane()
    session = morpho_core.RenderSession(scene, {"samples": 2}, start_resolution=16)
    session.start()
    next_picture(session, complete=True)
    with pytest.raises(ValueError, match="resolution"):
        session.set_camera(camera(10, 0))
    version = session.set_camera(camera(32, 20))
    picture = next_picture(session, 0, version, complete=True)
    assert (picture["width"], picture["height"]) == (32, 20)
    assert session.status()["frames_built"] == 1
    session.stop()
