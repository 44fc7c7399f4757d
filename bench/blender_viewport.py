"""Inside Blender WITH a window (bench/bench_viewport.py runs it under xvfb-run): the Rendered
viewport's floors on a scene (Fig. 1), driven from a timer as a user would. Writes a JSON file.

Measured, from ViewportSession.trace (time.monotonic() throughout):
- first picture: from setting the view to Rendered until the first picture is drawn;
- edit latency: from an object move or a material colour change until the first drawn picture
  that shows it, with the part until the core had published that picture ("ready");
- both decomposed into stages (bench/viewport_stages.py: Blender's depsgraph, export, the core
  scene edit, the session's frame (BVH, shading, spectral tables, light sampler), waves, drawing);
- orbit: pictures drawn per second while the view turns 3 degrees every 33 ms;
- 200 consecutive edits: resident memory and threads before and after;
- Blender's own redraw interval in the same run (the viewport idle, redraws forced), and the
  same orbit in Solid shading (Workbench): what drawing costs this machine (software OpenGL)
  whatever the engine.

Usage: xvfb-run ... blender --factory-startup -p 0 0 W H --addons morpho fig1.blend \
           --python bench/blender_viewport.py -- <out.json> <width> <height> <repeats> [thread nice]
"""

import json
import math
import os
import statistics
import sys
import time

import bpy
from mathutils import Quaternion

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "tests", "blender", "scripts"))
from ui_driver import Runner, process_status, stopped, trace  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import viewport_stages  # noqa: E402
from view3d_driver import camera_view_without_overlays, maximise, view3d  # noqa: E402

ARGS = sys.argv[sys.argv.index("--") + 1:]
OUT, WIDTH, HEIGHT, REPEATS = ARGS[0], int(ARGS[1]), int(ARGS[2]), int(ARGS[3])
if len(ARGS) > 4:  # the render threads' nice value (engine/viewport.py THREAD_NICE), to compare
    from morpho.engine import viewport as _viewport
    _viewport.THREAD_NICE = int(ARGS[4])
WAIT_S = 300.0
SHOTS = os.environ.get("MORPHO_VIEWPORT_SHOTS")  # a folder: screenshots of the area, outside the timings
results = {"error": None, "first_picture": [], "move": [], "colour": [], "orbit": [], "edits200": {}}


def shot(name):
    if not SHOTS:
        return
    window, area, region, _, _ = view3d()
    with bpy.context.temp_override(window=window, area=area, region=region):
        bpy.ops.screen.screenshot_area(filepath=os.path.join(SHOTS, f"{name}.png"))


def drawn(after=0, full=False):
    def ready():
        pixel = results.get("pixel_size", 1)
        return any(e["event"] == "draw" and (not full or e["divider"] == pixel) for e in trace()[after:])
    return ready


def first_draw_showing(mark, t0):
    """(drawn latency, ready latency, picture) for the first drawn picture showing the edit made
    at t0, whose sync is the first sync event after trace index `mark`; None while not there."""
    events = trace()[mark:]
    syncs = [e for e in events if e["event"] == "sync"]
    if not syncs:
        return None
    version = syncs[0]["scene_version"]
    for e in events:
        if e["event"] == "draw" and e["scene_version"] >= version:
            return e["t"] - t0, e["published_at"] - t0, e, syncs[0]
    return None


def colour_input(material):
    for node in material.node_tree.nodes:
        for name in ("Color", "Base Color"):
            socket = node.inputs.get(name)
            if socket is not None and socket.type == "RGBA" and not socket.is_linked:
                return socket
    raise RuntimeError(f"material '{material.name}' has no colour input")


def steps():
    maximise()
    yield 1.0
    window, area, region, space, rv3d = camera_view_without_overlays()
    results["region"] = [region.width, region.height]
    from morpho.export import settings
    results["pixel_size"] = settings.viewport_pixel_size(bpy.context.scene.morpho.preview_pixel_size,
                                                         bpy.context.preferences.system.pixel_size)
    results["viewport_samples"] = bpy.context.scene.morpho.preview_samples
    results["start_pixels"] = bpy.context.scene.morpho.preview_start_resolution
    results["status_before"] = process_status()

    # First picture after entering Rendered, REPEATS times.
    for _ in range(REPEATS):
        t0 = time.monotonic()
        space.shading.type = "RENDERED"
        yield drawn()
        first = next(e for e in trace() if e["event"] == "draw")
        sync = next(e for e in trace() if e["event"] == "sync")
        results["first_picture"].append({"drawn": first["t"] - t0, "ready": first["published_at"] - t0,
                                         "divider": first["divider"], "export": sync["seconds"],
                                         "stages": viewport_stages.stages(t0, sync, first)})
        if len(results["first_picture"]) == 1:
            shot("first_picture")
        space.shading.type = "SOLID"
        yield stopped
        yield 0.5

    # Edits while the viewport refines at full resolution (a long wave is in flight: the worst case).
    space.shading.type = "RENDERED"
    bug = next(o for o in bpy.context.scene.objects if o.type == "MESH" and o.name.lower().startswith("gold"))
    leaf = colour_input(bpy.data.materials["Leaf"])
    original = tuple(leaf.default_value)
    for i in range(2 * REPEATS):
        yield drawn(len(trace()), full=True)
        yield 0.3
        mark, kind = len(trace()), ("move", "colour")[i % 2]
        t0 = time.monotonic()
        if kind == "move":
            bug.location.x += 0.02 if i % 4 == 0 else -0.02
        else:
            leaf.default_value = (original[0] * (1.5 if i % 4 == 1 else 1.0), original[1], original[2], 1.0)
        yield lambda: first_draw_showing(mark, t0) is not None
        drawn_s, ready_s, picture, sync = first_draw_showing(mark, t0)
        results[kind].append({"drawn": drawn_s, "ready": ready_s, "divider": picture["divider"],
                              "sync": sync["seconds"], "update": sync["t"] - sync["seconds"] - t0,
                              "edits": sync["edits"], "stages": viewport_stages.stages(t0, sync, picture)})
        if i < 2:
            shot(f"{kind}_first_drawn")

    # Orbit in free navigation: 3 degrees every 33 ms for 4 s, REPEATS // 2 + 1 times.
    rv3d.view_perspective = "PERSP"
    for _ in range(REPEATS // 2 + 1):
        yield drawn(len(trace()), full=True)
        mark, start = len(trace()), time.monotonic()
        step = Quaternion((0.0, 0.0, 1.0), math.radians(3.0))
        while time.monotonic() - start < 4.0:
            rv3d.view_rotation = step @ rv3d.view_rotation
            area.tag_redraw()
            yield 0.033
        seconds = time.monotonic() - start
        events = [e for e in trace()[mark:] if e["t"] - start <= seconds]
        draws = [e for e in events if e["event"] == "draw"]
        views = [e for e in events if e["event"] == "view"]
        from morpho.engine import viewport
        own = [t for session in viewport.live_sessions() for t in list(session.draw_seconds)[-max(len(views), 1):]]
        results["orbit"].append({"seconds": seconds, "pictures": len(draws), "views": len(views),
                                 "view_draw": statistics.median(own) if own else None,
                                 "pictures_per_s": len(draws) / seconds, "views_per_s": len(views) / seconds,
                                 "dividers": sorted({e["divider"] for e in draws})})
        shot("orbit_end")

    # The same orbit in Solid shading (Blender's Workbench, no Morpho): what this machine's
    # drawing allows whatever the engine, in the same run.
    space.shading.type = "SOLID"
    yield stopped
    stamps = []
    handle = bpy.types.SpaceView3D.draw_handler_add(lambda: stamps.append(time.monotonic()), (), "WINDOW", "POST_PIXEL")
    start = time.monotonic()
    step = Quaternion((0.0, 0.0, 1.0), math.radians(3.0))
    while time.monotonic() - start < 4.0:
        rv3d.view_rotation = step @ rv3d.view_rotation
        area.tag_redraw()
        yield 0.033
    bpy.types.SpaceView3D.draw_handler_remove(handle, "WINDOW")
    results["solid_orbit_pictures_per_s"] = len(stamps) / (time.monotonic() - start)
    space.shading.type = "RENDERED"

    # 200 consecutive edits, one per event-loop pass, after 20 to warm up.
    rv3d.view_perspective = "CAMERA"

    def edit(i):
        if i % 2:
            bug.location.x += 0.002 * (1 if i % 4 == 1 else -1)
        else:
            leaf.default_value = (original[0] * (1.0 + 0.002 * (i % 50)), original[1], original[2], 1.0)
    for i in range(20):
        edit(i)
        yield 0.0
    yield drawn(len(trace()))
    before = process_status()
    for i in range(200):
        edit(i)
        yield 0.0
    yield drawn(len(trace()))
    after = process_status()
    space.shading.type = "SOLID"
    yield stopped
    results["edits200"] = {"before": before, "after": after, "stopped": process_status()}

    # Blender's own redraw interval in this run: Rendered, the picture complete, redraws forced.
    space.shading.type = "RENDERED"
    bpy.context.scene.morpho.preview_samples = 1
    yield lambda: any(e["event"] == "draw" and e["complete"] for e in trace())
    shot("complete")
    stamps = []
    handle = bpy.types.SpaceView3D.draw_handler_add(lambda: stamps.append(time.monotonic()), (), "WINDOW", "POST_PIXEL")
    start = time.monotonic()
    while time.monotonic() - start < 4.0:
        area.tag_redraw()
        yield 0.01
    bpy.types.SpaceView3D.draw_handler_remove(handle, "WINDOW")
    gaps = [b - a for a, b in zip(stamps, stamps[1:])]
    results["idle_redraw_interval"] = statistics.median(gaps) if gaps else None
    from morpho.engine import viewport
    own = [seconds for session in viewport.live_sessions() for seconds in list(session.draw_seconds)[-len(stamps):]]
    results["idle_view_draw"] = statistics.median(own) if own else None
    results["status_end"] = process_status()


def finish(error):
    results["error"] = error
    with open(OUT, "w") as stream:
        json.dump(results, stream, indent=1)


Runner(steps(), finish, WAIT_S).start()  # Blender quits at the end, maybe while rendering: part of the test
