"""`make bench-gi`: global illumination, Morpho against Cycles (issue 10; never a CI pass/fail).

    /usr/bin/python3 bench/gi.py [--scenes cornell fig2a interior fig2a_textured] [--runs 3] [--update-docs]

Scenes (blend_scenes/, built into build/scenes when missing or older than the scripts): the
Cornell box, Fig. 2a without the insect (Cycles cannot render the thin film; the plant, sun and
sky are the figure's), the interior lit through a window, and textured Fig. 2a without the insect
(image textures with alpha cut-outs and a normal map under the procedural HDR sky; not in the
default list: its converged references take long), each path traced with its 8 bounces of every
kind, no clamps; Cycles set up as the same path tracer (scene_kit.cycles_as_path_tracer).

In one Blender per scene (bench/gi_render.py):
- references: each engine at --reference-samples, as two half renders (seeds 0, 1); cached in
  build/bench/gi keyed by what they depend on (scene scripts, scale, samples, Blender, and for
  Morpho the compiled core and the add-on);
- a ladder of sample counts, Morpho and Cycles interleaved render by render, --runs times, each
  run with its own seed.

Measured:
- **error vs time**: relative RMSE = sqrt(mean (image - ref)^2 - var(ref)) / mean(ref) over the
  RGB of every pixel and the runs' seeds, against Cycles' converged reference (the yardstick) and, for Morpho, also
  against its own (noise alone); var(ref) is the reference's own noise (from its two halves),
  subtracted so that a finite reference does not floor the curve. Seconds: median over the
  runs of the Blender process's user + system CPU seconds around bpy.ops.render.render() (scene
  sync/export, BVH, render, result; both engines render in that process, one at a time), so that
  the other jobs of a shared machine do not time the engines; the wall seconds are shown beside.
- **time to Cycles' error**: for every ladder point of Cycles, the time Morpho needs for the same
  error (log-log interpolation along Morpho's curve) / Cycles' time; the goal is <= 1.0.
- **overheads apart**: Blender start-up + file load (until the script runs), and each engine's
  fixed cost per render = the intercept of seconds = a + b * samples fitted over the ladder;
  the ratio is given with and without it.
- **agreement at high samples**: the two references per block (gi_parity_checks, 4 x 4 blocks
  per channel): p90 of the relative error (floor 2 %).
- the path-ray rate against bare Embree (bench/bench_path_rays.py, floor 60 %).
Writes docs/gi.csv, docs/gi.png and with --update-docs the "gi" block of docs/PERFORMANCE.md.
"""
import argparse
import csv
import datetime
import hashlib
import json
import math
import pathlib
import subprocess
import sys
import time

import numpy as np

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
import bench_harness as harness  # noqa: E402
from docs_block import read_block, replace_block  # noqa: E402

ROOT = harness.ROOT
sys.path.insert(0, str(ROOT / "tests" / "blender"))
import gi_parity_checks  # noqa: E402

# scene -> (file in build/scenes, resolution scale of the bench)
# What a render's time is: the Blender process's user + system CPU seconds around it ("seconds":
# wall). On the shared machine the wall time mostly says what other jobs did.
CLOCK = "cpu_seconds"
SCENES = {"cornell": ("cornell.blend", 0.5), "fig2a": ("fig2a_no_insect.blend", 0.25),
          "interior": ("interior.blend", 0.5), "fig2a_textured": ("fig2a_textured_no_insect.blend", 0.25)}
DEFAULT_SCENES = ("cornell", "fig2a", "interior")
TIME_RATIO_GOAL = 1.0
PARITY_FLOOR = 0.02
PARITY_FLOORS = {"fig2a_textured": 0.03}   # issue 11: whole textured scenes, block p90
PATH_RAY_FLOOR = 0.60
CSV_COLUMNS = ("scene", "engine", "samples", "seconds", "seconds_min", "wall_seconds", "rmse_vs_cycles", "rmse_vs_own",
               "width", "height", "bounces")


def ensure_scenes(scenes_dir, files):
    """Builds every scene (blend_scenes/build_all.py) when one of `files` is missing or older
    than a blend_scenes script."""
    newest = max(p.stat().st_mtime for p in (ROOT / "blend_scenes").glob("*.py"))
    paths = [pathlib.Path(scenes_dir) / f for f in files]
    if any(not p.exists() or p.stat().st_mtime < newest for p in paths):
        print("building the scenes (blend_scenes/build_all.py)", flush=True)
        harness.run_blender(["--python-exit-code", "1", "--python", ROOT / "blend_scenes" / "build_all.py",
                             "--", "--output-dir", scenes_dir])


def digest(paths, *extra):
    h = hashlib.sha256()
    for path in paths:
        h.update(pathlib.Path(path).read_bytes())
    h.update(json.dumps(extra).encode())
    return h.hexdigest()[:16]


def blender_version():
    out = subprocess.run([harness.BLENDER, "--version"], capture_output=True, text=True).stdout
    return out.splitlines()[0] if out else "?"


def reference_dirs(work, scene, scale, samples):
    sources = sorted((ROOT / "blend_scenes").glob("*.py")) + [ROOT / "bench" / "gi_render.py"]
    common = (scene, scale, samples, blender_version())
    core = next((harness.BUILD_DIR / "python").glob("morpho_core*.so"))
    addon = sorted((ROOT / "python_addon" / "morpho").rglob("*.py"))
    return (work / f"{scene}_cycles_{digest(sources, *common)}",
            work / f"{scene}_morpho_{digest(sources + [core] + addon, *common)}")


def run_scene(scene, args):
    """Renders one scene's references and ladder in one Blender: (records, startup seconds, ladder dir)."""
    blend_name, scale = SCENES[scene]
    scale *= args.scale
    blend = pathlib.Path(args.scenes_dir) / blend_name
    work = pathlib.Path(args.work_dir)
    cycles_ref, morpho_ref = reference_dirs(work, scene, scale, args.reference_samples)
    ladder_dir = work / f"{scene}_ladder"
    records = []
    for engine, ref_dir in (("MORPHO", morpho_ref), ("CYCLES", cycles_ref)):
        ref_dir.mkdir(parents=True, exist_ok=True)
        if all((ref_dir / f"{engine.lower()}_reference_{s}.npy").exists() for s in (0, 1)):
            continue
        print(f"{scene}: {engine} reference at {args.reference_samples} spp", flush=True)
        _, output = harness.run_blender([blend, "--python-exit-code", "1", "--python", ROOT / "bench" / "gi_render.py",
                                         "--", "--out-dir", ref_dir, "--scale", scale, "--engines", engine,
                                         "--reference-samples", args.reference_samples, "--runs", 0])
        records += harness.tagged_records(output, "render")
    print(f"{scene}: ladder {args.ladder} x {args.runs} runs, Morpho and Cycles interleaved", flush=True)
    ladder_dir.mkdir(parents=True, exist_ok=True)
    for old in ladder_dir.glob("*.npy"):
        old.unlink()
    for engine, ref_dir in (("morpho", morpho_ref), ("cycles", cycles_ref)):
        for seed in (0, 1):   # gi_render.py skips references that are there
            target = ladder_dir / f"{engine}_reference_{seed}.npy"
            target.symlink_to(ref_dir / f"{engine}_reference_{seed}.npy")
    launched = time.time()
    _, output = harness.run_blender([blend, "--python-exit-code", "1", "--python", ROOT / "bench" / "gi_render.py",
                                     "--", "--out-dir", ladder_dir, "--scale", scale, "--ladder", *args.ladder,
                                     "--runs", args.runs, "--reference-samples", args.reference_samples])
    ready = harness.tagged_records(output, "ready")[0]["clock"]
    ladder = harness.tagged_records(output, "render")
    _attach_done_phases(output, ladder)
    return records + ladder, ready - launched, ladder_dir


def _attach_done_phases(output, records):
    """Morpho's Done line ('Done | Export .. | Build .. | BVH .. | Render ..') precedes its record."""
    last = None
    iterator = iter(records)
    for line in output.splitlines():
        if "Done |" in line:
            last = line
        elif line.startswith("@@render "):
            record = next(iterator)
            if record["engine"] == "MORPHO" and last is not None:
                record["phases"] = harness.parse_done_line(last)
            last = None


def relative_rmse(images, ref_pair):
    """sqrt(mean (image - ref)^2 - var(ref)) / mean(ref) over RGB, the squared error averaged over
    the images (renders with different seeds); ref = mean of its two halves."""
    a, b = (np.asarray(r, np.float64)[..., :3] for r in ref_pair)
    ref = 0.5 * (a + b)
    mse = float(np.mean([np.mean((np.asarray(image, np.float64)[..., :3] - ref) ** 2) for image in images]))
    ref_variance = float(np.mean((a - b) ** 2)) / 4.0
    return math.sqrt(max(mse - ref_variance, 0.0)) / float(ref.mean())


def fit_overhead(points):
    """Least-squares seconds = a + b * samples over (samples, seconds): (a, b)."""
    s = np.array([p[0] for p in points], float)
    t = np.array([p[1] for p in points], float)
    b, a = np.polyfit(s, t, 1)
    return float(a), float(b)


def time_at_error(curve, error):
    """(seconds, measured) at which a (seconds, error) curve reaches `error`: interpolated in
    log-log between its neighbouring points (measured True), or extrapolated by at most one
    doubling of time past its last point along its last segment (False); None otherwise."""
    curve = sorted(p for p in curve if p[0] > 0 and p[1] > 0)
    if not (error > 0) or len(curve) < 2:
        return None
    for (t0, e0), (t1, e1) in zip(curve, curve[1:]):
        if (e0 - error) * (e1 - error) <= 0.0 and e0 != e1:
            f = math.log(error / e0) / math.log(e1 / e0)
            return math.exp(math.log(t0) + f * math.log(t1 / t0)), True
    (t0, e0), (t1, e1) = curve[-2], curve[-1]
    if error < e1 < e0:
        t = math.exp(math.log(t1) + math.log(error / e1) / math.log(e1 / e0) * math.log(t1 / t0))
        if t <= 2.0 * t1:
            return t, False
    return None


class SceneResult:
    def __init__(self, name, records, startup, ladder_dir):
        self.name, self.startup, self.dir = name, startup, ladder_dir
        load = lambda engine: tuple(np.load(ladder_dir / f"{engine}_reference_{s}.npy") for s in (0, 1))  # noqa: E731
        self.refs = {"cycles": load("cycles"), "morpho": load("morpho")}
        ladder = [r for r in records if r["role"] == "ladder"]
        self.width, self.height, self.bounces = ladder[0]["width"], ladder[0]["height"], ladder[0]["bounces"]
        self.rows = []
        for engine in ("morpho", "cycles"):
            for spp in sorted({r["samples"] for r in ladder}):
                mine = [r for r in ladder if r["engine"].lower() == engine and r["samples"] == spp]
                times = [r[CLOCK] for r in mine]
                runs = sorted({r["run"] for r in ladder})
                image = [np.load(ladder_dir / f"{engine}_{spp}_{run}.npy") for run in runs]
                self.rows.append({"scene": name, "engine": engine, "samples": spp, "seconds": harness.median(times),
                                  "seconds_min": min(times),
                                  "wall_seconds": harness.median([r["seconds"] for r in mine]),
                                  "rmse_vs_cycles": relative_rmse(image, self.refs["cycles"]),
                                  "rmse_vs_own": relative_rmse(image, self.refs[engine]), "width": self.width,
                                  "height": self.height, "bounces": self.bounces})
        self.morpho_phases = [r["phases"] for r in ladder if r.get("phases")]
        self.reference_seconds = {r["engine"].lower(): r["seconds"] for r in records if r["role"] == "reference"}
        self.cpu_share = {e: harness.median([r["cpu_seconds"] / r["seconds"] for r in ladder
                                             if r["engine"].lower() == e and r["seconds"] > 0])
                          for e in ("morpho", "cycles")}

    def curve(self, engine, key="rmse_vs_cycles", overhead=0.0):
        return [(r["seconds"] - overhead, r[key]) for r in self.rows if r["engine"] == engine]

    def overheads(self):
        return {e: fit_overhead([(r["samples"], r["seconds"]) for r in self.rows if r["engine"] == e])
                for e in ("morpho", "cycles")}

    def time_ratios(self, without_overhead=False):
        """[(Cycles spp, Cycles seconds, error, Morpho seconds at that error, ratio)]."""
        fits = self.overheads()
        out = []
        for spp, seconds, error in [(r["samples"], r["seconds"], r["rmse_vs_cycles"]) for r in self.rows
                                    if r["engine"] == "cycles"]:
            c_overhead = fits["cycles"][0] if without_overhead else 0.0
            m_overhead = fits["morpho"][0] if without_overhead else 0.0
            found = time_at_error(self.curve("morpho", overhead=m_overhead), error)
            cycles = seconds - c_overhead
            morpho, measured = found if found else (None, False)
            out.append((spp, cycles, error, morpho, morpho / cycles if morpho and cycles > 0 else None, measured))
        return out

    def parity(self):
        return gi_parity_checks.compare_noisy_blocks(self.refs["cycles"], self.refs["morpho"], (4, 4))


def median_ratio(ratios):
    values = [r[4] for r in ratios if r[4] is not None]
    return harness.median(values) if values else float("nan")


def scene_markdown(s):
    fits = s.overheads()
    lines = [f"**{s.name}** ({s.width}x{s.height}, {s.bounces} bounces; Blender start-up + file load "
             f"{s.startup:.2f} s, not in any time below):", "",
             "| engine | spp | CPU seconds (median) | wall seconds (median) | rel. RMSE vs Cycles ref | vs own ref |",
             "|---|---|---|---|---|---|"]
    for r in s.rows:
        lines.append(f"| {r['engine']} | {r['samples']} | {r['seconds']:.3f} | {r['wall_seconds']:.3f} | "
                     f"{r['rmse_vs_cycles']:.4f} | "
                     f"{r['rmse_vs_own']:.4f} |")
    lines += ["", "| Cycles spp | Cycles CPU s | error | Morpho CPU s at that error | Morpho / Cycles time |",
              "|---|---|---|---|---|"]
    for spp, cycles, error, morpho, ratio, measured in s.time_ratios():
        mark = "" if measured else " (extrapolated)"
        lines.append(f"| {spp} | {cycles:.3f} | {error:.4f} | {morpho:.3f}{mark} | {ratio:.2f} |" if ratio else
                     f"| {spp} | {cycles:.3f} | {error:.4f} | outside Morpho's range | - |")
    with_o, without_o = median_ratio(s.time_ratios()), median_ratio(s.time_ratios(True))
    verdict = "met" if with_o <= TIME_RATIO_GOAL else "NOT met"
    parity = s.parity()
    floor = PARITY_FLOORS.get(s.name, PARITY_FLOOR)
    phases = s.morpho_phases[-1] if s.morpho_phases else {}
    lines += ["",
              f"- time to Cycles' error, median over the ladder: **{with_o:.2f}x** Cycles' time (goal <= "
              f"{TIME_RATIO_GOAL:.1f}: {verdict}); without each engine's fixed cost per render: {without_o:.2f}x",
              f"- CPU seconds per wall second (median; 2 = both cores busy): Morpho {s.cpu_share['morpho']:.2f}, "
              f"Cycles {s.cpu_share['cycles']:.2f}",
              f"- fixed cost per render (intercept of CPU seconds vs spp): Morpho {fits['morpho'][0]:.3f} s (Done line of "
              f"its last render: export {phases.get('export', 0):.3f} s, BVH {phases.get('bvh', 0):.3f} s), Cycles "
              f"{fits['cycles'][0]:.3f} s; per sample: Morpho {1e3 * fits['morpho'][1]:.2f} ms, Cycles "
              f"{1e3 * fits['cycles'][1]:.2f} ms",
              f"- references ({', '.join(f'{e} {t:.0f} s' for e, t in s.reference_seconds.items()) or 'cached'}): "
              f"per block, Morpho / Cycles p90 error {parity.p90_error:.2%} (floor {floor:.0%}: "
              f"{'met' if parity.p90_error <= floor else 'NOT met'}), their noise p90 {parity.p90_noise:.2%}, "
              f"mean ratio {parity.mean_ratio:.4f}"]
    return "\n".join(lines)


def path_ray_rate():
    """bench/bench_path_rays.py's table (path rays vs bare Embree on the same rays)."""
    env = dict(__import__("os").environ, PYTHONPATH=str(harness.BUILD_DIR / "python"))
    out = subprocess.run([sys.executable, str(ROOT / "bench" / "bench_path_rays.py")], capture_output=True, text=True,
                         env=env, timeout=3600)
    if out.returncode != 0:
        return f"bench_path_rays.py failed: {out.stderr[-500:]}"
    return out.stdout.strip()


def write_csv(path, rows):
    with open(path, "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=CSV_COLUMNS, lineterminator="\n")
        writer.writeheader()
        for r in rows:
            writer.writerow({k: (f"{r[k]:.5f}" if isinstance(r[k], float) else r[k]) for k in CSV_COLUMNS})


def plot(rows, path):
    """One panel per scene from the CSV rows (error against CPU seconds, log-log)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    scenes = [name for name in SCENES if any(r["scene"] == name for r in rows)]
    fig, axes = plt.subplots(1, len(scenes), figsize=(4.6 * len(scenes), 4.0), squeeze=False)
    for ax, name in zip(axes[0], scenes):
        mine = [r for r in rows if r["scene"] == name]
        for engine, key, style, label in (("cycles", "rmse_vs_cycles", "s-", "Cycles"),
                                          ("morpho", "rmse_vs_cycles", "o-", "Morpho (vs Cycles' reference)"),
                                          ("morpho", "rmse_vs_own", "o--", "Morpho (vs its own reference)")):
            points = sorted((float(r["seconds"]), float(r[key])) for r in mine if r["engine"] == engine)
            ax.loglog([p[0] for p in points], [p[1] for p in points], style, label=label,
                      color="tab:orange" if engine == "cycles" else "tab:blue", alpha=1.0 if key == "rmse_vs_cycles" else 0.5)
        ax.set_title(f"{name} ({mine[0]['width']}x{mine[0]['height']}, {mine[0]['bounces']} bounces)")
        ax.set_xlabel("CPU seconds (bpy.ops.render.render, user + system, median)"
                      if all(r.get("wall_seconds") not in (None, "") for r in mine) else "seconds (median)")
        ax.grid(True, which="both", alpha=0.3)
    axes[0][0].set_ylabel("relative RMSE against the converged reference")
    axes[0][0].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)


def kept_sections(text, scenes):
    """{scene: its markdown section} of a previous gi block for the scenes not measured now."""
    kept, current = {}, None
    for line in (text or "").splitlines():
        header = next((name for name in SCENES if line.startswith(f"**{name}**")), None)
        if header is not None:
            current = header if header not in scenes else None
            if current:
                kept[current] = []
        elif line.startswith(("Path rays against bare Embree", "Run ")):
            current = None
        if current and not line.startswith("(kept from"):
            kept[current].append(line)
    return {name: "\n".join(lines).strip() for name, lines in kept.items()}


def kept_rows(path, scenes):
    """The rows of an existing CSV for the scenes not measured now (a run of one scene keeps the
    others in the CSV and the chart); older CSVs have no wall_seconds (their seconds are wall)."""
    path = pathlib.Path(path)
    if not path.exists():
        return []
    with open(path, newline="") as f:
        return [{k: r.get(k, "") for k in CSV_COLUMNS} for r in csv.DictReader(f) if r["scene"] not in scenes]


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--scenes", nargs="+", default=list(DEFAULT_SCENES), choices=list(SCENES))
    parser.add_argument("--scenes-dir", default=str(harness.BUILD_DIR / "scenes"))
    parser.add_argument("--work-dir", default=str(harness.BUILD_DIR / "bench" / "gi"))
    parser.add_argument("--runs", type=int, default=3)
    parser.add_argument("--ladder", type=int, nargs="+", default=[4, 8, 16, 32, 64, 128, 256])
    parser.add_argument("--reference-samples", type=int, default=2048)
    parser.add_argument("--scale", type=float, default=1.0, help="times each scene's bench resolution scale")
    parser.add_argument("--no-path-rays", action="store_true")
    parser.add_argument("--csv", default=str(ROOT / "docs" / "gi.csv"))
    parser.add_argument("--png", default=str(ROOT / "docs" / "gi.png"))
    parser.add_argument("--update-docs", action="store_true")
    args = parser.parse_args()
    load_before = harness.load_average()
    ensure_scenes(args.scenes_dir, [SCENES[s][0] for s in args.scenes])
    results = []
    for scene in args.scenes:
        records, startup, ladder_dir = run_scene(scene, args)
        results.append(SceneResult(scene, records, startup, ladder_dir))
        print(scene_markdown(results[-1]), flush=True)
    rays = "" if args.no_path_rays else path_ray_rate()
    load_after = harness.load_average()
    rows = kept_rows(args.csv, args.scenes) + [r for s in results for r in s.rows]
    write_csv(args.csv, rows)
    plot(rows, args.png)
    notes = (f"Run {datetime.date.today()}, {harness.machine_description()}, shared with other engineers' "
             f"builds and tests: load average {load_before[0]:.2f} before, {load_after[0]:.2f} after (1-minute). "
             f"Both engines in the same Blender, render by render interleaved, median of {args.runs} runs; "
             f"references at {args.reference_samples} spp (two halves).")
    docs = ROOT / "docs" / "PERFORMANCE.md"
    kept = kept_sections(read_block(docs, "gi") if docs.exists() else None, args.scenes)
    sections = {s.name: scene_markdown(s) for s in results}
    sections.update({name: f"{body}\n\n(kept from an earlier run: a run of some scenes keeps the others; seconds of "
                          "runs before CPU timing are wall seconds)" for name, body in kept.items()})
    text = "\n\n".join(sections[name] for name in SCENES if name in sections)
    if rays:
        text += (f"\n\nPath rays against bare Embree on the same rays (`bench/bench_path_rays.py`, floor "
                 f"{PATH_RAY_FLOOR:.0%} = ratio {PATH_RAY_FLOOR:.2f}):\n\n```\n{rays}\n```")
    text += "\n\n" + notes
    print(text)
    print(f"wrote {args.csv} and {args.png}")
    if args.update_docs:
        replace_block(ROOT / "docs" / "PERFORMANCE.md", "gi", text,
                      heading="## Global illumination against Cycles (`make bench-gi`)")


if __name__ == "__main__":
    main()
