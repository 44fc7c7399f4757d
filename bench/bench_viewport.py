"""`make bench-viewport`: the Rendered viewport's floors (issue 12) on Fig. 1 (never a CI
pass/fail). Runs the real Blender UI under xvfb-run with the 3D view maximised to WIDTHxHEIGHT
(bench/blender_viewport.py measures inside it) and reports medians against the floors:

- first picture after entering Rendered <= 1 s;
- an object move or a material colour change shows in the next drawn picture <= 100 ms;
- a camera orbit draws >= 10 pictures/s at the start resolution;
- 200 consecutive edits: resident memory grows <= 5 %, no render threads left after leaving
  Rendered; quitting Blender while the viewport renders exits cleanly.

    /usr/bin/python3 bench/bench_viewport.py [--runs 1] [--repeats 5] [--scene fig1] [--nice N] [--screenshots DIR]
        [--update-docs]
"""
import argparse
import datetime
import json
import pathlib
import shutil
import subprocess
import sys
import tempfile

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))

import bench_harness as harness  # noqa: E402
import viewport_core  # noqa: E402
import viewport_stages  # noqa: E402
from docs_block import replace_block  # noqa: E402

ROOT = harness.ROOT
FLOORS = {"first_picture_s": 1.0, "edit_latency_s": 0.1, "orbit_pictures_per_s": 10.0, "rss_growth": 0.05}


def run_once(scene, width, height, repeats, out, nice=None, screenshots=None):
    xvfb = shutil.which("xvfb-run")
    if xvfb is None:
        raise RuntimeError("xvfb-run not found: scripts/install_deps.sh installs xvfb, xauth, libgl1-mesa-dri")
    command = [xvfb, "-a", "-s", "-screen 0 1600x1000x24", harness.BLENDER, "--factory-startup", "-p", "0", "0",
               str(width), str(height), "--addons", "morpho", scene, "--python", ROOT / "bench" / "blender_viewport.py",
               "--", out, width, height, repeats, *([] if nice is None else [nice])]
    env = harness.blender_environment()
    if screenshots:
        pathlib.Path(screenshots).mkdir(parents=True, exist_ok=True)
        env["MORPHO_VIEWPORT_SHOTS"] = str(pathlib.Path(screenshots).resolve())
    process = subprocess.run(list(map(str, command)), env=env, capture_output=True, text=True, timeout=3600)
    output = process.stdout + process.stderr
    if not pathlib.Path(out).exists():
        raise RuntimeError(f"the viewport benchmark wrote nothing (exit {process.returncode}):\n{output[-3000:]}")
    result = json.loads(pathlib.Path(out).read_text())
    crashed = process.returncode != 0 or "Segmentation fault" in output or "Traceback" in output
    result["quit_cleanly"] = not crashed
    if result["error"]:
        raise RuntimeError(result["error"])
    return result


def ms(seconds):
    return f"{seconds * 1000:.0f} ms"


def summarise(runs):
    med = harness.median
    first = [p for r in runs for p in r["first_picture"]]
    moves = [e for r in runs for e in r["move"]]
    colours = [e for r in runs for e in r["colour"]]
    orbits = [o for r in runs for o in r["orbit"]]
    growth = [r["edits200"]["after"]["rss"] / r["edits200"]["before"]["rss"] - 1.0 for r in runs]
    return {
        "region": runs[0]["region"], "pixel_size": runs[0]["pixel_size"],
        "viewport_samples": runs[0]["viewport_samples"], "start_pixels": runs[0]["start_pixels"],
        "first_drawn": med([p["drawn"] for p in first]), "first_ready": med([p["ready"] for p in first]),
        "first_export": med([p["export"] for p in first]), "first_divider": med([p["divider"] for p in first]),
        "move_drawn": med([e["drawn"] for e in moves]), "move_ready": med([e["ready"] for e in moves]),
        "move_sync": med([e["sync"] for e in moves]), "move_update": med([e["update"] for e in moves]),
        "colour_drawn": med([e["drawn"] for e in colours]), "colour_ready": med([e["ready"] for e in colours]),
        "colour_sync": med([e["sync"] for e in colours]), "colour_update": med([e["update"] for e in colours]),
        "move_mesh_exports": sum(e["edits"]["meshes"] for e in moves),
        "colour_materials": max(e["edits"]["materials"] for e in colours),
        "orbit_pictures_per_s": med([o["pictures_per_s"] for o in orbits]),
        "orbit_views_per_s": med([o["views_per_s"] for o in orbits]),
        "solid_orbit_pictures_per_s": med([r["solid_orbit_pictures_per_s"] for r in runs
                                           if r.get("solid_orbit_pictures_per_s")]),
        "orbit_dividers": sorted({d for o in orbits for d in o["dividers"]}),
        "rss_growth": max(growth),
        "threads_left": max(r["edits200"]["stopped"]["wave_threads"] for r in runs),
        "threads_before_after": [(r["edits200"]["before"]["threads"], r["edits200"]["stopped"]["threads"]) for r in runs],
        "idle_redraw_interval": med([r["idle_redraw_interval"] for r in runs if r["idle_redraw_interval"]]),
        "idle_view_draw": med([r["idle_view_draw"] for r in runs if r.get("idle_view_draw")]),
        "orbit_view_draw": med([o["view_draw"] for o in orbits if o.get("view_draw")]),
        "quit_cleanly": all(r["quit_cleanly"] for r in runs),
        "samples": {"first": len(first), "move": len(moves), "colour": len(colours), "orbit": len(orbits)},
        "stages": {kind: viewport_stages.medians([e["stages"] for e in entries if "stages" in e])
                   for kind, entries in (("first", first), ("move", moves), ("colour", colours))},
    }


def verdict(value, floor, at_most=True):
    met = value <= floor if at_most else value >= floor
    return "met" if met else "**not met**"


def core_alone(scene, width, height, repeats, tmp):
    """The session's own timings on the same scene, no Blender (bench/viewport_core.py)."""
    sys.path.insert(0, str(harness.BUILD_DIR / "python"))
    import morpho_core

    npz = pathlib.Path(tmp) / f"{scene.stem}.npz"
    harness.dump_scene(scene, npz)
    return viewport_core.measure(morpho_core, npz, width, height, repeats)


def docs_block(summary, scene, load_before, load_after, runs, core=None):
    s = summary
    edit = max(s["move_drawn"], s["colour_drawn"])
    rows = [
        ("First picture after entering Rendered", f"≤ {ms(FLOORS['first_picture_s'])}",
         f"{ms(s['first_drawn'])} drawn (ready in the core after {ms(s['first_ready'])}; export {ms(s['first_export'])}; "
         f"first picture at 1/{s['first_divider']:.0f} resolution)",
         verdict(s["first_drawn"], FLOORS["first_picture_s"])),
        ("Object move → next drawn picture", f"≤ {ms(FLOORS['edit_latency_s'])}",
         f"{ms(s['move_drawn'])} drawn (view_update called after {ms(s['move_update'])}, took {ms(s['move_sync'])}; "
         f"ready {ms(s['move_ready'])}; meshes re-exported: {s['move_mesh_exports']})",
         verdict(s["move_drawn"], FLOORS["edit_latency_s"])),
        ("Material colour → next drawn picture", f"≤ {ms(FLOORS['edit_latency_s'])}",
         f"{ms(s['colour_drawn'])} drawn (view_update after {ms(s['colour_update'])}, took {ms(s['colour_sync'])}; "
         f"ready {ms(s['colour_ready'])}; materials recompiled: {s['colour_materials']})",
         verdict(s["colour_drawn"], FLOORS["edit_latency_s"])),
        ("Camera orbit, pictures drawn per second", f"≥ {FLOORS['orbit_pictures_per_s']:.0f}/s",
         f"{s['orbit_pictures_per_s']:.1f}/s (views drawn {s['orbit_views_per_s']:.1f}/s; dividers "
         f"{', '.join(f'1/{d}' for d in s['orbit_dividers'])}; the same orbit in Solid shading, Blender's Workbench: "
         f"{s['solid_orbit_pictures_per_s']:.1f}/s)",
         verdict(s["orbit_pictures_per_s"], FLOORS["orbit_pictures_per_s"], at_most=False)),
        ("200 consecutive edits: resident memory", "≤ +5 %", f"{100 * s['rss_growth']:+.1f} %",
         verdict(s["rss_growth"], FLOORS["rss_growth"])),
        ("Render threads left after leaving Rendered", "0", str(s["threads_left"]),
         "met" if s["threads_left"] == 0 else "**not met**"),
        ("Quit Blender while the viewport renders", "no crash, no hang", "clean exit" if s["quit_cleanly"] else "crash",
         "met" if s["quit_cleanly"] else "**not met**"),
    ]
    stage_columns = [(heading, s["stages"][kind], total) for heading, kind, total in (
        ("entering Rendered", "first", s["first_drawn"]), ("object move", "move", s["move_drawn"]),
        ("colour edit", "colour", s["colour_drawn"])) if s["stages"].get(kind)]
    if core is not None and core.get("stages"):
        stage_columns += [(f"{heading}, core alone", core["stages"][kind], core[kind + "_median"])
                          for heading, kind in (("start", "first"), ("move", "move"), ("colour", "colour"))]
    lines = [
        f"Fig. 1 ({scene.name}), 3D view {s['region'][0]}x{s['region'][1]} (maximised, overlays off), camera view; "
        f"viewport samples {s['viewport_samples']}, pixel size {s['pixel_size']}, start pixels {s['start_pixels']}. "
        f"Medians of {s['samples']['first']} entries into Rendered, {s['samples']['move']} moves, "
        f"{s['samples']['colour']} colour edits, {s['samples']['orbit']} orbits of 4 s, in {runs} Blender run(s).",
        "",
        "| floor (issue 12) | target | measured | |",
        "|---|---|---|---|",
        *[f"| {a} | {b} | {c} | {d} |" for a, b, c, d in rows],
        "",
        f"\"drawn\" is what the user sees: until Blender has drawn the picture; \"ready\" is until the core published it "
        f"(the session's own latency). Blender's own redraw interval in the same run, the viewport idle and redraws "
        f"forced: {ms(s['idle_redraw_interval'])}, of which Morpho's view_draw {ms(s['idle_view_draw'])} (during the "
        f"orbit: {ms(s['orbit_view_draw'])} per view_draw); the rest is Blender drawing with Mesa's llvmpipe (software "
        f"OpenGL under Xvfb) on the same two cores.",
        *([] if not stage_columns else [
            "",
            "Where the time goes, from the action to the first drawn picture that shows it (bench/viewport_stages.py; "
            "the viewport's trace and the core session's picture timings; core alone: from start() or the edit call "
            "until the picture is ready, no Blender):",
            "",
            *viewport_stages.table(stage_columns)]),
        *([] if core is None else [
            "",
            f"The session alone on the same scene and view size, no Blender (bench/viewport_core.py, medians): first "
            f"picture {ms(core['first_median'])} after start(), a move ready after {ms(core['move_median'])}, a material "
            f"colour after {ms(core['colour_median'])}, an orbit (next view set as soon as the last one's first "
            f"picture is ready) {core['orbit_pictures_per_s']:.0f} pictures/s."]),
        f"Run {datetime.date.today()}, {harness.machine_description()}; load average {load_before:.2f} before, "
        f"{load_after:.2f} after (1-minute): the machine is shared by several engineers; reproduce with "
        f"`make bench-viewport`.",
    ]
    return "\n".join(lines)


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--scene", default="fig1")
    parser.add_argument("--runs", type=int, default=1, help="Blender runs")
    parser.add_argument("--repeats", type=int, default=5, help="measurements of each kind per run")
    parser.add_argument("--width", type=int, default=1280)
    parser.add_argument("--height", type=int, default=720)
    parser.add_argument("--nice", type=int, default=None,
                        help="the viewport render threads' nice value instead of engine/viewport.py's THREAD_NICE")
    parser.add_argument("--screenshots", default=None,
                        help="a folder for screenshots of the 3D view (first picture, first edits, orbit, complete)")
    parser.add_argument("--update-docs", action="store_true")
    args = parser.parse_args()
    scene = harness.BUILD_DIR / "scenes" / f"{args.scene}.blend"
    if not scene.exists():
        raise SystemExit(f"{scene} is missing: run 'make scenes'")
    load_before = harness.load_average()[0]
    runs = []
    with tempfile.TemporaryDirectory() as tmp:
        for run in range(args.runs):
            runs.append(run_once(scene, args.width, args.height, args.repeats, pathlib.Path(tmp) / f"run{run}.json",
                                 args.nice, args.screenshots if run == 0 else None))
        core = core_alone(scene, args.width, args.height, args.repeats, tmp)
    load_after = harness.load_average()[0]
    summary = summarise(runs)
    print(json.dumps(dict(summary, core=core), indent=1, default=str))
    block = docs_block(summary, scene, load_before, load_after, args.runs, core)
    print(block)
    if args.update_docs:
        replace_block(ROOT / "docs" / "PERFORMANCE.md", "viewport", block, heading="## Rendered viewport (`make bench-viewport`)")


if __name__ == "__main__":
    main()
