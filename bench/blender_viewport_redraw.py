"""Inside Blender WITH a window: what a Rendered redraw costs, variant by variant, interleaved in
one run. Each variant orbits as bench/blender_viewport.py does (3 degrees + area.tag_redraw()
every 33 ms) for SECONDS and counts the 3D view's redraws (a POST_PIXEL handler) and the new
pictures drawn (the viewport session's trace). Variants:
  morpho                     the add-on as it is
  noop                       Morpho's view_draw does nothing: Blender's own redraw, the floor
  solid                      Blender's Workbench (Solid shading)
  still / region / still_region   no rotation / region.tag_redraw() / both
  noupload / nodraw / profile     no texture upload / no texture draw / cProfile of view_draw
  session:NAME=VALUE[+...]   engine/viewport.py constants set (e.g. VIEW_SETTLE_S=0.0), then a new
                             session (Solid and back to Rendered) before the orbit

Usage (the add-on built in build/addon, bench/bench_viewport.py's Blender command):
  BLENDER_USER_SCRIPTS=build/addon xvfb-run -a -s "-screen 0 1600x1000x24" blender --factory-startup \
      -p 0 0 1280 720 --addons morpho build/scenes/fig1.blend --python bench/blender_viewport_redraw.py \
      -- out.json ROUNDS SECONDS VARIANT,VARIANT,...
"""
import json
import math
import os
import statistics
import sys
import time

import bpy
from mathutils import Quaternion

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
sys.path.insert(0, os.path.join(ROOT, "tests", "blender", "scripts"))
from ui_driver import Runner, trace  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from view3d_driver import camera_view_without_overlays, maximise  # noqa: E402

ARGS = sys.argv[sys.argv.index("--") + 1:]
OUT, ROUNDS, SECONDS = ARGS[0], int(ARGS[1]), float(ARGS[2])
VARIANTS = ARGS[3].split(",")
res = {"error": None, "variants": {v: [] for v in VARIANTS}}


def steps():
    maximise()
    yield 1.0
    window, area, region, space, rv3d = camera_view_without_overlays()
    space.shading.type = "RENDERED"
    yield lambda: any(e["event"] == "draw" for e in trace())
    yield 2.0
    rv3d.view_perspective = "PERSP"
    from morpho.engine import viewport, viewport_draw
    original_draw = viewport.ViewportSession.draw
    original_upload = viewport_draw.PictureTexture.upload
    original_tdraw = viewport_draw.PictureTexture.draw
    res["region"] = [region.width, region.height]
    for _ in range(ROUNDS):
        for name in VARIANTS:
            rotate, tag = True, area.tag_redraw
            if name.startswith("session:"):  # module overrides, then a new session: "session:VIEW_SETTLE_S=0"
                for item in name.split(":", 1)[1].split("+"):
                    key, value = item.split("=")
                    setattr(viewport, key, float(value) if "." in value else int(value))
                space.shading.type = "SOLID"
                yield lambda: not viewport.live_sessions()
                yield 0.3
                space.shading.type = "RENDERED"
                yield lambda: any(e["event"] == "draw" for e in trace())
                yield 1.5
            if name == "solid":
                space.shading.type = "SOLID"
            elif name == "noop":
                viewport.ViewportSession.draw = lambda self, engine, context, depsgraph: None
            elif name == "still":
                rotate = False
            elif name == "region":
                tag = region.tag_redraw
            elif name == "still_region":
                rotate, tag = False, region.tag_redraw
            elif name == "noupload":
                viewport_draw.PictureTexture.upload = lambda self, picture: setattr(self, "version", picture["version"])
            elif name == "profile":
                import cProfile
                prof = cProfile.Profile()
                def profiled(self, engine, context, depsgraph, _draw=original_draw):
                    prof.enable()
                    try:
                        return _draw(self, engine, context, depsgraph)
                    finally:
                        prof.disable()
                viewport.ViewportSession.draw = profiled
            elif name == "nodraw":
                viewport_draw.PictureTexture.draw = lambda self, engine, scene, w, h: None
            yield 0.5
            stamps, pre = [], []
            h1 = bpy.types.SpaceView3D.draw_handler_add(lambda: stamps.append(time.perf_counter()), (), "WINDOW", "POST_PIXEL")
            h0 = bpy.types.SpaceView3D.draw_handler_add(lambda: pre.append(time.perf_counter()), (), "WINDOW", "PRE_VIEW")
            cpu0, t0 = time.process_time(), time.perf_counter()
            mark = len(trace())
            step = Quaternion((0.0, 0.0, 1.0), math.radians(3.0))
            while time.perf_counter() - t0 < SECONDS:
                if rotate:
                    rv3d.view_rotation = step @ rv3d.view_rotation
                tag()
                yield 0.033
            seconds = time.perf_counter() - t0
            cpu = time.process_time() - cpu0
            bpy.types.SpaceView3D.draw_handler_remove(h1, "WINDOW")
            bpy.types.SpaceView3D.draw_handler_remove(h0, "WINDOW")
            draws = [e for e in trace()[mark:] if e["event"] == "draw"]
            sessions = viewport.live_sessions()
            own = list(sessions[0].draw_seconds)[-max(len(stamps), 1):] if sessions else []
            # PRE_VIEW -> POST_PIXEL of the same redraw: the draw manager's part of it.
            inner = [b - a for a, b in zip(pre, stamps) if b > a]
            res["variants"][name].append({
                "redraws_per_s": len(stamps) / seconds, "pictures_per_s": len(draws) / seconds,
                "interval_ms": 1000 * statistics.median([b - a for a, b in zip(stamps, stamps[1:])]) if len(stamps) > 2 else None,
                "pre_to_post_ms": 1000 * statistics.median(inner) if inner else None,
                "view_draw_ms": 1000 * statistics.median(own) if own else None,
                "process_cpu_per_redraw_ms": 1000 * cpu / max(len(stamps), 1),
                "load": os.getloadavg()[0]})
            if name == "profile":
                import io
                import pstats
                out = io.StringIO()
                pstats.Stats(prof, stream=out).sort_stats("cumulative").print_stats(30)
                res.setdefault("profile", []).append(out.getvalue())
            space.shading.type = "RENDERED"
            viewport.ViewportSession.draw = original_draw
            viewport_draw.PictureTexture.upload = original_upload
            viewport_draw.PictureTexture.draw = original_tdraw
    for name, runs in res["variants"].items():
        print(name, "median redraws/s", statistics.median(r["redraws_per_s"] for r in runs),
              "pictures/s", statistics.median(r["pictures_per_s"] for r in runs), flush=True)


def finish(error):
    res["error"] = error
    with open(OUT, "w") as f:
        json.dump(res, f, indent=1)


Runner(steps(), finish, 300.0).start()
