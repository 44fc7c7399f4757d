"""Inside Blender WITH a window (under xvfb-run): drives the Rendered viewport from a timer, as a
user would, and writes <out>/results.json plus the screenshots it compared.

Cases, in order: the camera view against F12 at probe points, a material edit, free navigation
(perspective, against F12 through a camera placed at the view), an orthographic view, the
render border, resizes, rapid edits, a deleted object, cancel (leaving Rendered), an engine
switch, material previews, loading another file while rendering, and quitting while rendering.

Usage: xvfb-run -a -s "-screen 0 1600x1000x24" blender --factory-startup -p 0 0 W H scene.blend \
           --python viewport_cases.py -- <out_dir> <other.blend>
"""

import json
import os
import sys
import time

import bpy
import numpy as np
from bpy_extras.object_utils import world_to_camera_view
from bpy_extras.view3d_utils import location_3d_to_region_2d
from mathutils import Euler, Vector

sys.path.insert(0, os.path.dirname(__file__))
import kit  # noqa: E402
from ui_driver import Runner, process_status as status_dict, sessions, stopped, trace  # noqa: E402
from viewport_scene import PROBES  # noqa: E402

OUT, OTHER = kit.script_args()[:2]
WAIT_S = float(os.environ.get("MORPHO_VIEWPORT_WAIT_S", "180"))  # a loaded machine draws slowly: waits are generous, never timed assertions
results = {"cases": {}, "error": None, "done": False}


def view3d():
    window = bpy.context.window_manager.windows[0]
    area = next(a for a in window.screen.areas if a.type == "VIEW_3D")
    region = next(r for r in area.regions if r.type == "WINDOW")
    space = area.spaces.active
    return window, area, region, space, space.region_3d


def process_status():
    status = status_dict()
    return status["wave_threads"], status["threads"], status["rss"]


def complete_after(mark, kinds=("sync", "view", "settings", "start")):
    """Waits for a complete picture drawn that shows every edit recorded since trace index `mark`."""
    def ready():
        events = trace()[mark:]
        versions = [e["scene_version"] for e in events if e["event"] in kinds]
        if not versions:
            return False
        latest = max(versions)
        return any(e["event"] == "draw" and e["complete"] and e["scene_version"] >= latest for e in events)
    return ready


def probe_points(names=None):
    points = {}
    for probe, (name, local) in PROBES.items():
        obj = bpy.data.objects.get(name)
        if obj is not None and (names is None or probe in names):
            points[probe] = tuple(obj.matrix_world @ Vector(local))
    return points


def patch(pixels, row, col, half):
    rows, cols = pixels.shape[:2]
    r0, r1 = max(0, row - half), min(rows, row + half + 1)
    c0, c1 = max(0, col - half), min(cols, col + half + 1)
    return [float(v) for v in pixels[r0:r1, c0:c1, :3].reshape(-1, 3).mean(axis=0)]


def viewport_colours(name, points):
    """Screenshot of the 3D view; the colour around each world point as the viewport shows it."""
    window, area, region, space, rv3d = view3d()
    path = os.path.join(OUT, f"{name}.png")
    with bpy.context.temp_override(window=window, area=area, region=region):
        bpy.ops.screen.screenshot_area(filepath=path)
    pixels = kit.load_pixels(path)  # row 0 = top, the whole area
    colours = {}
    for probe, point in points.items():
        xy = location_3d_to_region_2d(region, rv3d, Vector(point))
        if xy is None:
            continue
        x, y = region.x - area.x + xy.x, region.y - area.y + xy.y  # bottom-up within the area
        colours[probe] = patch(pixels, pixels.shape[0] - 1 - int(y), int(x), 3)
    return colours, pixels, (region.x - area.x, region.y - area.y, region.width, region.height)


def render_colours(name, points):
    """F12 (the final render, Standard view transform) and the colour around each world point."""
    scene = bpy.context.scene
    scene.render.filepath = os.path.join(OUT, f"{name}.png")
    scene.render.image_settings.file_format = "PNG"
    bpy.ops.render.render(write_still=True)
    pixels = kit.load_pixels(scene.render.filepath)
    height, width = pixels.shape[:2]
    colours = {}
    for probe, point in points.items():
        u, v, depth = world_to_camera_view(scene, scene.camera, Vector(point))
        if depth > 0 and 0 <= u < 1 and 0 <= v < 1:
            colours[probe] = patch(pixels, int((1 - v) * height), int(u * width), 1)
    return colours


def record(case, **values):
    entry = results["cases"].setdefault(case, {})
    entry.update(values)
    waves, threads, rss = process_status()
    entry.setdefault("status", []).append({"wave_threads": waves, "threads": threads, "rss": rss,
                                           "sessions": len(sessions())})


def shading(kind):
    view3d()[3].shading.type = kind


def red_colour(rgb):
    node = bpy.data.materials["Red"].node_tree.nodes["Diffuse BSDF"]
    node.inputs["Color"].default_value = (*rgb, 1.0)


def cases():
    window, area, region, space, rv3d = view3d()
    bpy.context.preferences.system.use_region_overlap = False  # the sidebar then resizes the view
    space.overlay.show_overlays = False
    rv3d.view_perspective = "CAMERA"
    record("start")

    # Camera view: the viewport shows what F12 renders.
    start = time.monotonic()
    shading("RENDERED")
    yield complete_after(0)
    events = trace()
    first = next(e for e in events if e["event"] == "draw")
    points = probe_points()
    viewport, _, region_box = viewport_colours("camera_view", points)
    record("camera_view", viewport=viewport, render=render_colours("camera_view_f12", points),
           first_draw_seconds=first["t"] - start, first_divider=first["divider"], region=region_box,
           pictures=[(e["width"], e["height"], e["divider"], e["samples"]) for e in events if e["event"] == "draw"])

    # A material edit appears, and matches F12 again.
    mark = len(trace())
    red_colour((0.1, 0.7, 0.1))
    yield complete_after(mark)
    events = trace()[mark:]
    sync = next(e for e in events if e["event"] == "sync")
    record("material_edit", viewport=viewport_colours("material_edit", points)[0],
           render=render_colours("material_edit_f12", points), edits=sync["edits"])

    # Free navigation, perspective: against F12 through a camera moved to the view.
    mark = len(trace())
    rv3d.view_perspective = "PERSP"
    rv3d.view_location = (0.0, 0.0, 0.4)
    rv3d.view_distance = 8.5
    rv3d.view_rotation = Euler((1.05, 0.0, 0.55)).to_quaternion()
    area.tag_redraw()
    yield complete_after(mark)
    free = viewport_colours("free_view", points)[0]
    camera = bpy.context.scene.camera
    saved = camera.matrix_world.copy()
    with bpy.context.temp_override(window=window, area=area, region=region):
        bpy.ops.view3d.camera_to_view()
    record("free_view", viewport=free, render=render_colours("free_view_f12", points),
           frames_built=sessions()[0].status()["frames_built"])
    camera.matrix_world = saved

    # Orthographic: diffuse colours do not depend on the view direction.
    mark = len(trace())
    rv3d.view_perspective = "ORTHO"
    area.tag_redraw()
    yield complete_after(mark)
    ortho, ortho_pixels, box = viewport_colours("ortho_view", points)
    record("ortho_view", viewport=ortho, render=results["cases"]["material_edit"]["render"])

    # Render border in the viewport: only its inside is rendered.
    mark = len(trace())
    space.use_render_border = True
    space.render_border_min_x, space.render_border_max_x = 0.3, 0.7
    space.render_border_min_y, space.render_border_max_y = 0.3, 0.7
    area.tag_redraw()
    yield complete_after(mark)
    _, border_pixels, box = viewport_colours("border", {})
    x0, y0, w, h = box
    top = border_pixels.shape[0] - 1

    def at(pixels, fx, fy):
        return patch(pixels, top - int(y0 + fy * h), int(x0 + fx * w), 1)
    record("border", inside=[at(border_pixels, 0.5, 0.5), at(ortho_pixels, 0.5, 0.5)],
           outside=[at(border_pixels, fx, fy) for fx, fy in ((0.1, 0.1), (0.9, 0.15), (0.15, 0.85))],
           outside_before=[at(ortho_pixels, fx, fy) for fx, fy in ((0.1, 0.1), (0.9, 0.15), (0.15, 0.85))])
    space.use_render_border = False

    # Resizes while rendering: the sidebar shrinks the view, quickly, six times.
    rv3d.view_perspective = "CAMERA"
    for _ in range(6):
        space.show_region_ui = not space.show_region_ui
        yield 0.05
    space.show_region_ui = True
    mark = len(trace())
    area.tag_redraw()
    yield 0.5
    yield complete_after(mark)
    region = view3d()[2]
    last = [e for e in trace() if e["event"] == "draw"][-1]
    record("resize", region=[region.width, region.height], picture=[last["width"], last["height"], last["divider"]])
    space.show_region_ui = False

    # Rapid edits: forty, one per event-loop pass, moving the cube and changing its colour.
    mark = len(trace())
    rss_before = process_status()[2]
    cube = bpy.data.objects["Cube"]
    for i in range(40):
        cube.location.x += 0.01
        red_colour((0.1 + 0.015 * i, 0.7 - 0.01 * i, 0.1))
        yield 0.0
    yield complete_after(mark)
    points = probe_points()
    syncs = [e for e in trace()[mark:] if e["event"] == "sync"]
    record("rapid_edits", viewport=viewport_colours("rapid_edits", points)[0],
           render=render_colours("rapid_edits_f12", points), syncs=len(syncs),
           mesh_exports=sum(e["edits"]["meshes"] for e in syncs),
           moves=sum(e["edits"]["moved_instances"] for e in syncs), rss=[rss_before, process_status()[2]])

    # A light, the world and one mesh's geometry: each edit touches only itself.
    def synced(mark):
        return lambda: any(e["event"] == "sync" for e in trace()[mark:])

    touched = {}
    for name, change in (
            ("light", lambda: setattr(bpy.data.lights["Sun"], "energy", 3.5)),
            ("world", lambda: bpy.data.worlds[0].node_tree.nodes["Background"].inputs["Strength"].__setattr__(
                "default_value", 1.2)),
            ("geometry", lambda: (bpy.data.objects["Cube"].data.vertices[0].co.__setattr__("z", -0.6),
                                  bpy.data.objects["Cube"].data.update()))):
        mark = len(trace())
        change()
        yield synced(mark)
        touched[name] = next(e for e in trace()[mark:] if e["event"] == "sync")["edits"]
    record("touched", edits=touched)

    # A deleted object, mid-render.
    mark = len(trace())
    red_colour((0.8, 0.08, 0.05))
    yield 0.0
    ball = probe_points(["ball"])
    bpy.data.objects.remove(bpy.data.objects["Ball"])
    yield complete_after(mark)
    record("deleted", viewport=viewport_colours("deleted", ball)[0], render=render_colours("deleted_f12", ball),
           removed=sum(e["edits"]["removed_instances"] for e in trace()[mark:] if e["event"] == "sync"))

    # Cancel: leaving Rendered while a restart renders stops the session and its threads.
    red_colour((0.2, 0.2, 0.8))
    yield 0.0
    shading("SOLID")
    yield stopped
    record("cancel")

    # Engine switch while rendering, then back.
    shading("RENDERED")
    yield lambda: any(e["event"] == "draw" for e in trace())
    bpy.context.scene.render.engine = "BLENDER_WORKBENCH"
    yield stopped
    record("engine_switch_away")
    bpy.context.scene.render.engine = "MORPHO"
    red_colour((0.1, 0.15, 0.9))  # an edit in the same pass as the engine starts (before any picture)
    yield complete_after(0)
    record("engine_switch_back", viewport=viewport_colours("engine_switch_back", probe_points(["cube_top"]))[0])

    # Material previews render with Morpho (films visible) in Blender's preview job.
    film = bpy.data.objects["Film"]
    bpy.context.view_layer.objects.active = film
    film.select_set(True)
    yield 0.5
    properties = next(a for a in window.screen.areas if a.type == "PROPERTIES")
    properties.spaces.active.context = "MATERIAL"
    properties.tag_redraw()
    yield lambda: any(call["preview"] for call in PREVIEW_CALLS)
    yield 1.0
    icon = bpy.data.materials["Film"].preview
    pixels = np.array(icon.icon_pixels_float[:], dtype=np.float32).reshape(*tuple(icon.icon_size)[::-1], 4)
    record("preview", calls=PREVIEW_CALLS[:], icon=[float(v) for v in pixels[..., :3].reshape(-1, 3).std(axis=0)],
           icon_mean=[float(v) for v in pixels[..., :3].reshape(-1, 3).mean(axis=0)])

    # Loading another file while the viewport renders.
    red_colour((0.9, 0.5, 0.1))
    yield 0.0
    bpy.ops.wm.open_mainfile(filepath=OTHER)
    yield stopped
    record("load_file_stopped")
    window, area, region, space, rv3d = view3d()
    space.overlay.show_overlays = False
    rv3d.view_perspective = "CAMERA"
    shading("RENDERED")
    yield complete_after(0)
    record("load_file_rendered", objects=sorted(o.name for o in bpy.data.objects))

    # Quitting while rendering (the test checks Blender exits cleanly).
    bpy.data.objects["Cube"].location.z += 0.2
    yield 0.2
    record("quit")


PREVIEW_CALLS = []


def instrument_previews():
    from morpho.engine import render_engine, session

    class CountingSession(session.RenderSession):
        def run(self):
            start = time.monotonic()
            super().run()
            PREVIEW_CALLS.append({"preview": bool(self.engine.is_preview), "seconds": time.monotonic() - start,
                                  "size": [self.engine.resolution_x, self.engine.resolution_y],
                                  "errors": list(self.report.errors)})

    render_engine.RenderSession = CountingSession


def finish(error):
    results["done"] = error is None
    if error:
        results["error"] = error
        results["trace"] = trace()[-40:]
        results["session_status"] = [s.status() for s in sessions()]
    with open(os.path.join(OUT, "results.json"), "w") as stream:
        json.dump(results, stream, indent=1)


kit.enable_morpho()
instrument_previews()
Runner(cases(), finish, WAIT_S, poll_s=0.02).start()
