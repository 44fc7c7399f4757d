"""Where the time from a user's action to the drawn picture goes in the Rendered viewport: the
stages between the action (entering Rendered, an edit) at t0 and Blender's view_draw drawing the
first picture that shows it, from the viewport's trace (engine/viewport.py: its "sync" event and
its "draw" event, whose picture carries the core session's timings, render_session.h
SessionTimings). All times are time.monotonic() seconds; the stages add up to the whole.

Used inside Blender (bench/blender_viewport.py) and by bench/bench_viewport.py to summarise.
"""
import statistics

# (key, what it is), in the order they happen.
STAGES = (
    ("until_view_update", "Blender: the action until view_update is called (depsgraph evaluation)"),
    ("export", "view_update: Blender data -> plain data (export/caches)"),
    ("pause", "view_update: the wave in flight stopping (begin_edit)"),
    ("apply", "view_update: the core scene's edits (the whole scene on entering Rendered)"),
    ("until_request", "until the session is asked (entering Rendered: Blender's first view_draw starts it)"),
    ("queue", "the session thread taking the change (a wave in flight stopping)"),
    ("bvh", "frame: BVH build, or commit of the edits"),
    ("shading", "frame: materials for the mode"),
    ("spectral", "frame: spectral tables"),
    ("integrator", "frame: integrator and light sampler (SceneLights)"),
    ("earlier_waves", "coarser waves of this restart before the one drawn, and their films"),
    ("wave", "the wave of the picture drawn"),
    ("publish", "film -> picture"),
    ("until_drawn", "until a view_draw draws it (Blender's redraw: software OpenGL here)"),
)
KEYS = tuple(key for key, _ in STAGES)
FRAME = ("bvh", "shading", "spectral", "integrator")


def stages(t0, sync, draw):
    """The stages (dict key -> seconds) from t0 to the draw event `draw`, through the view_update
    `sync` event that carried the action. Sums to draw["t"] - t0."""
    timings = draw["timings"]
    update_start = sync["t"] - sync["seconds"]
    out = {
        "until_view_update": update_start - t0,
        "export": sync["export_seconds"],
        "pause": sync["pause_seconds"],
        "apply": sync["apply_seconds"],
        "until_request": timings["requested_at"] - sync["t"],
        "queue": timings["restart_at"] - timings["requested_at"],
        "bvh": timings["bvh_seconds"],
        "shading": timings["shading_seconds"],
        "spectral": timings["spectral_seconds"],
        "integrator": timings["integrator_seconds"],
        "wave": timings["wave_seconds"],
        "publish": timings["publish_seconds"],
        "until_drawn": draw["t"] - draw["published_at"],
    }
    # export + pause + apply is the sync's duration; what is left of the restart is the coarser waves.
    restart = draw["published_at"] - timings["restart_at"]
    out["earlier_waves"] = restart - sum(out[k] for k in FRAME) - out["wave"] - out["publish"]
    return {key: out[key] for key in KEYS}


def core_stages(t0, picture):
    """The core-alone version (bench/viewport_core.py): from t0 (start() or an edit call) to the
    picture being ready, without Blender. The edit call itself is "apply"."""
    timings = picture["timings"]
    out = dict.fromkeys(KEYS, 0.0)
    out.update({
        "apply": timings["requested_at"] - t0,
        "queue": timings["restart_at"] - timings["requested_at"],
        "bvh": timings["bvh_seconds"], "shading": timings["shading_seconds"],
        "spectral": timings["spectral_seconds"], "integrator": timings["integrator_seconds"],
        "wave": timings["wave_seconds"], "publish": timings["publish_seconds"],
    })
    out["earlier_waves"] = (picture["published_at"] - timings["restart_at"] - sum(out[k] for k in FRAME)
                            - out["wave"] - out["publish"])
    return out


def medians(entries):
    """Per-stage medians of a list of stage dicts (they no longer add up exactly)."""
    return {key: statistics.median(e[key] for e in entries) for key in KEYS} if entries else {}


def table(columns):
    """A markdown table: one row per stage that took >= 0.5 ms in some column; columns is a list of
    (heading, median stage dict, median total seconds)."""
    def ms(seconds):
        return f"{seconds * 1000:.0f}" if seconds >= 0.0005 else ("0" if seconds > -0.0005 else f"{seconds * 1000:.0f}")
    lines = ["| stage (ms, medians) | " + " | ".join(h for h, _, _ in columns) + " |",
             "|---" * (len(columns) + 1) + "|"]
    for key, what in STAGES:
        if all(abs(c.get(key, 0.0)) < 0.0005 for _, c, _ in columns):
            continue
        lines.append(f"| {what} | " + " | ".join(ms(c.get(key, 0.0)) for _, c, _ in columns) + " |")
    lines.append("| **total** (median of the totals) | " + " | ".join(f"**{ms(t)}**" for _, _, t in columns) + " |")
    return lines
