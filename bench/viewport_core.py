"""The viewport's render session alone, without Blender's drawing: Fig. 1 exported by the
add-on (bench/scene_dump.py), built by its scene writer, rendered by morpho_core.RenderSession
with the viewport's settings (wave threads at the viewport's nice value), timed from Python:

- first picture: from session.start() on a fresh core scene until the first picture is ready;
- edit latency: from an edit (an instance move, a material colour) made while a full-resolution
  wave renders until a picture showing it is ready;
- orbit: the camera turned 3 degrees and the next view set as soon as the previous one's first
  picture is ready (the session's own pictures per second at the start resolution).

bench/bench_viewport.py prints these beside the in-Blender numbers (the time Blender takes to
draw a picture is the difference).
"""
import pathlib
import statistics
import sys
import time

import numpy as np

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))

import scene_io  # noqa: E402
import viewport_stages  # noqa: E402

VIEWPORT_NICE = 10  # engine/viewport.py THREAD_NICE


def _wait_picture(session, newer_than=0, scene_version=0, full=False, timeout=300.0):
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        picture = session.picture(newer_than)
        if picture is not None and picture["scene_version"] >= scene_version and (not full or picture["divider"] == 1):
            return picture
        time.sleep(0.0005)
    raise TimeoutError("the session published no picture in time")


def _rotated(matrix, degrees):
    c, s = np.cos(np.radians(degrees)), np.sin(np.radians(degrees))
    turn = np.array([[c, -s, 0, 0], [s, c, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]])
    return turn @ matrix


def measure(core, npz, width=1280, height=720, repeats=5, samples=32, start_resolution=64):
    from morpho.engine.scene_writer import CoreSceneWriter
    from morpho.engine.builder import edits_from_scene_data

    data, _ = scene_io.load_scene_data(npz)
    settings = dict(data.settings, samples=samples)
    settings.pop("spectral_exr", None)
    camera = dict(data.camera, resolution_x=width, resolution_y=height, resolution_percentage=100)
    out = {"first": [], "move": [], "colour": [], "orbit_pictures_per_s": None,
           "stages": {"first": [], "move": [], "colour": []}}

    def new_session():
        writer = CoreSceneWriter(core)
        writer.apply(edits_from_scene_data(data))
        writer.scene.set_camera(camera)
        session = core.RenderSession(writer.scene, settings, 1, start_resolution, thread_nice=VIEWPORT_NICE)
        return writer, session

    for _ in range(repeats):
        writer, session = new_session()
        start = time.monotonic()
        session.start()
        picture = _wait_picture(session)
        out["first"].append(time.monotonic() - start)
        out["stages"]["first"].append(viewport_stages.core_stages(start, picture))
        session.stop()

    writer, session = new_session()
    session.start()
    bug = next(key for key, instance in writer.instance_ids.items()
               if data.instances[key[0]].name.lower().startswith("gold"))
    matrix = data.instances[bug[0]].matrix.copy()
    leaf = data.materials["Leaf"]
    for i in range(2 * repeats):
        picture = _wait_picture(session, full=True)
        time.sleep(0.1)  # into the next full-resolution wave
        start = time.monotonic()
        if i % 2 == 0:
            matrix[0, 3] += 0.02 if i % 4 == 0 else -0.02
            writer.scene.set_instance_transform(writer.instance_ids[bug], matrix)
        else:
            element = dict(leaf["elements"][0], color=[c * (1.5 if i % 4 == 1 else 1.0) for c in leaf["elements"][0]["color"]])
            writer.scene.replace_material(writer.material_ids["Leaf"], dict(leaf, elements=[element] + leaf["elements"][1:]))
        version = session.status()["scene_version"]
        shown = _wait_picture(session, picture["version"], version)
        kind = "move" if i % 2 == 0 else "colour"
        out[kind].append(time.monotonic() - start)
        out["stages"][kind].append(viewport_stages.core_stages(start, shown))

    view = np.asarray(camera["matrix"], dtype=np.float64)
    start, pictures = time.monotonic(), 0
    while time.monotonic() - start < 4.0:
        view = _rotated(view, 3.0)
        writer.scene.set_camera(dict(camera, matrix=view))
        _wait_picture(session, 0, session.status()["scene_version"])
        pictures += 1
    out["orbit_pictures_per_s"] = pictures / (time.monotonic() - start)
    session.stop()
    out.update({key + "_median": statistics.median(out[key]) for key in ("first", "move", "colour")})
    out["stages"] = {key: viewport_stages.medians(entries) for key, entries in out["stages"].items()}
    return out
