"""`make bench-table1`: Dong et al. 2006, Table 1, on Morpho (never a CI pass/fail).

    /usr/bin/python3 bench/table1.py [--runs 3] [--scenes fig1 fig2a fig2b fig2a_textured fig2b_textured]
        [--update-docs]

In one run:
1. the blend_scenes figures (build/scenes/<fig>.blend and <fig>_no_insect.blend; built with
   blend_scenes/build_all.py when missing) are exported through the add-on (bench/scene_dump.py);
2. the core renders each dump in hybrid, spectral and rgb mode at the scene's resolution,
   samples and spectral representation, all configurations interleaved, median of --runs;
   "seconds" = core Scene build + BVH + spectral setup + tracing (bench_harness.py), export apart;
3. `blender -b <fig>.blend -E MORPHO -f 1` per file: the whole command, and its Done line's
   render time beside the Python-driven hybrid time (they run the same data, same settings);
4. Cycles (the renderer a user would pick instead) at the samples that match Morpho's noise on
   the scene without the insect (measured from two seeds each, bench/noise.py), and at equal
   samples; Cycles and Morpho both timed around bpy.ops.render.render() in Blender.
The textured figures (blend_scenes/fig2a_textured.py, fig2b_textured.py: image-textured, alpha-cut,
normal-mapped blades under a procedural HDR world) are measured with the path integrator only: the
Whitted tracer lights from the world by cosine samples and never finds the sun disc of an HDR
(their sun). They have no Cycles rows (its noise match is made with the Whitted tracer); their
spectral / hybrid ratio is printed beside their untextured figure's.
Writes docs/table1.csv (scene,mode,insect,seconds,triangles,width,height) and with
--update-docs the generated block of docs/PERFORMANCE.md.
"""
import argparse
import csv
import datetime
import pathlib
import sys

import numpy as np

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))

import bench_harness as harness  # noqa: E402
import noise  # noqa: E402
import scene_io  # noqa: E402
from docs_block import replace_block  # noqa: E402

ROOT = harness.ROOT
MODES = ("hybrid", "spectral", "rgb")
# The paper's Whitted tracer (max depth 6) and the path integrator (the scenes' Light Paths: 8
# bounces of every kind): Table 1 without and with global illumination.
INTEGRATORS = ("whitted", "path")
RATIO_FLOOR = 1.10  # the issue: Fig. 2a hybrid with insect / rgb without insect
FLOOR_SCENES = ("fig2a", "fig2a_textured")   # issues 3 and 11: the floor holds on both
CSV_COLUMNS = ("scene", "integrator", "mode", "insect", "seconds", "triangles", "width", "height")
# Dong et al. 2006, Table 1 (P4 3.2 GHz): seconds (with insect, without), triangles (plant, insect).
PAPER = {
    "fig1": {"label": "Fig. 1", "size": (680, 680), "triangles": (18086, 49832),
             "hybrid": (7.63, 3.12), "spectral": (80.23, 45.66)},
    "fig2a": {"label": "Fig. 2a", "size": (600, 600), "triangles": (32848, 0),
              "hybrid": (12.84, 11.02), "spectral": (188.49, 173.38)},
    "fig2b": {"label": "Fig. 2b", "size": (600, 600), "triangles": (60894, 0),
              "hybrid": (15.97, 13.08), "spectral": (234.13, 198.52)},
}
# The textured figures: figure -> the untextured figure it textures (same plant, insect, camera).
TEXTURED = {"fig2a_textured": "fig2a", "fig2b_textured": "fig2b"}
# Scenes lit by an HDR sun, which only the path integrator samples (the module docstring).
PATH_ONLY = set(TEXTURED) | {"test_card_hdr"}
# Scenes without a "_no_insect" twin.
SINGLE = {"test_card_d65", "test_card_f11", "test_card_hdr"}


def scene_integrators(scene, integrators):
    """The integrators of `integrators` that measure `scene`."""
    return [g for g in integrators if g == "path" or scene not in PATH_ONLY]


def label(scene):
    base = TEXTURED.get(scene, scene)
    text = PAPER[base]["label"] if base in PAPER else scene
    return f"{text} textured" if scene in TEXTURED else text


def blend_path(scenes_dir, scene, insect):
    return pathlib.Path(scenes_dir) / f"{scene}{'' if insect else '_no_insect'}.blend"


def ensure_scenes(scenes_dir, scenes):
    """Builds the scene files (blend_scenes/build_all.py) when one is missing or older than a
    blend_scenes script."""
    files = [blend_path(scenes_dir, s, insect) for s in scenes
             for insect in ((True,) if s in SINGLE else (True, False))]
    scripts = list((ROOT / "blend_scenes").glob("*.py"))
    newest_script = max((p.stat().st_mtime for p in scripts), default=0.0)
    stale = [p for p in files if not p.exists() or p.stat().st_mtime < newest_script]
    if stale:
        print(f"building the scenes ({', '.join(p.name for p in stale)} missing or older than blend_scenes/)",
              flush=True)
        harness.run_blender(["--python-exit-code", "1", "--python", ROOT / "blend_scenes" / "build_all.py",
                             "--", "--output-dir", scenes_dir])


class Table1Run:
    def __init__(self, core, args):
        self.core, self.args = core, args
        self.work = pathlib.Path(args.work_dir)
        self.data = {}      # (scene, insect) -> SceneData
        self.export = {}    # (scene, insect) -> export seconds (inside Blender)
        self.core_times = {}   # (scene, insect, mode, integrator) -> [seconds]
        self.core_stats = {}   # (scene, insect, mode, integrator) -> stats of the last run
        self.core_phases = {}  # (scene, insect, mode, integrator) -> [phases of each run] (harness.time_core_render)
        self.core_cpu = {}     # (scene, insect, mode, integrator) -> [CPU seconds of each run]
        self.command = {}   # (scene, insect) -> {"wall": s, "render": s, ...}
        self.cycles = {}    # scene -> calibration and timings

    def dump(self):
        for scene in self.args.scenes:
            for insect in (True, False):
                blend = blend_path(self.args.scenes_dir, scene, insect)
                npz = self.work / "dumps" / f"{blend.stem}.npz"
                record = harness.dump_scene(blend, npz)
                data, _ = scene_io.load_scene_data(npz)
                if self.args.samples:
                    data.settings = dict(data.settings, samples=self.args.samples)
                self.data[scene, insect] = data
                self.export[scene, insect] = record["export_seconds"]

    def time_core(self):
        jobs = [(s, i, m, g) for g in self.args.integrators for s in self.args.scenes for i in (True, False)
                for m in MODES if g in scene_integrators(s, self.args.integrators)]

        def measure(job):
            scene, insect, mode, integrator = job
            data = self.data[scene, insect]
            return harness.time_core_render(self.core, data, harness.core_settings(data, mode, integrator=integrator))

        def keep(index, run, result):
            self.core_stats[jobs[index]] = result["stats"]
            self.core_phases.setdefault(jobs[index], []).append(result["phases"])
            self.core_cpu.setdefault(jobs[index], []).append(result["cpu_seconds"])

        times = harness.interleaved(jobs, self.args.runs, measure, keep)
        self.core_times = {jobs[i]: t for i, t in times.items()}

    def time_blender_command(self):
        for scene in self.args.scenes:
            for insect in (True, False):
                blend = blend_path(self.args.scenes_dir, scene, insect)
                runs = [harness.morpho_command_render(blend, self.work / "frames" / blend.stem,
                                                      samples=self.args.samples)
                        for _ in range(self.args.blender_runs)]
                self.command[scene, insect] = {
                    "wall": harness.median([r[0] for r in runs]),
                    **{k: harness.median([r[1][k] for r in runs]) for k in runs[0][1]}}

    def time_cycles(self):
        for scene in self.args.scenes:
            if scene in PATH_ONLY:
                continue
            data = self.data[scene, False]
            samples = int(data.settings.get("samples", 16))
            images = [harness.time_core_render(self.core, data, harness.core_settings(
                data, "hybrid", seed=seed, integrator="whitted"))[1]["combined"] for seed in (0, 1)]
            morpho_noise = noise.relative_noise(*images)
            blend = blend_path(self.args.scenes_dir, scene, False)
            calibration = harness.blender_renders(blend, "CYCLES", seeds=(0, 1), save_dir=self.work / "cycles" / scene,
                                                  extra=("--samples", samples))
            cycles_noise = noise.relative_noise(*[np.load(r["image"]) for r in calibration])
            matched = noise.samples_for_noise(samples, cycles_noise, morpho_noise)
            entry = {"morpho_samples": samples, "morpho_noise": morpho_noise, "cycles_noise": cycles_noise,
                     "matched_samples": matched}
            for insect in (True, False):
                blend = blend_path(self.args.scenes_dir, scene, insect)
                for key, engine, spp in (("cycles", "CYCLES", matched), ("cycles_equal_samples", "CYCLES", samples),
                                         ("morpho_f12", "MORPHO", samples)):
                    records = harness.blender_renders(blend, engine, runs=self.args.blender_runs,
                                                      extra=("--samples", spp, "--integrator", "WHITTED"))
                    entry[key, insect] = harness.median([r["seconds"] for r in records])
            self.cycles[scene] = entry

    def seconds(self, scene, insect, mode, integrator="whitted"):
        return harness.median(self.core_times[scene, insect, mode, integrator])

    def cpu_seconds(self, scene, insect, mode, integrator="whitted"):
        return harness.median(self.core_cpu[scene, insect, mode, integrator])

    def csv_rows(self):
        rows = []
        for scene in self.args.scenes:
            for insect in (True, False):
                data = self.data[scene, insect]
                width, height = scene_io.resolution(data)
                modes = [(g, m, self.seconds(scene, insect, m, g))
                         for g in scene_integrators(scene, self.args.integrators) for m in MODES]
                if scene in self.cycles:
                    modes += [("whitted", "cycles", self.cycles[scene]["cycles", insect]),
                              ("whitted", "morpho_f12", self.cycles[scene]["morpho_f12", insect])]
                for integrator, mode, seconds in modes:
                    rows.append({"scene": scene, "integrator": integrator, "mode": mode,
                                 "insect": "yes" if insect else "no", "seconds": f"{seconds:.4f}",
                                 "triangles": data.num_triangles, "width": width, "height": height})
        return rows


def write_csv(path, rows):
    path = pathlib.Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    with open(path, "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=CSV_COLUMNS, lineterminator="\n")
        writer.writeheader()
        writer.writerows(rows)


def table_markdown(run, integrator):
    """Table 1's shape (one row per figure; with / without insect) plus the ratios."""
    lines = ["| scene | size | triangles (with insect) | hybrid | spectral | rgb | w/o insect: hybrid | spectral | rgb "
             "| spectral / hybrid | hybrid / rgb w/o insect | paper: spectral / hybrid | paper: hybrid / w/o insect |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for scene in run.args.scenes:
        if integrator not in scene_integrators(scene, run.args.integrators):
            continue
        data = run.data[scene, True]
        w, h = scene_io.resolution(data)
        with_i = [run.seconds(scene, True, m, integrator) for m in MODES]
        without = [run.seconds(scene, False, m, integrator) for m in MODES]
        paper = PAPER.get(scene)
        paper_ratio = f"{paper['spectral'][0] / paper['hybrid'][0]:.1f}" if paper else "-"
        paper_insect = f"{paper['hybrid'][0] / paper['hybrid'][1]:.2f}" if paper else "-"
        lines.append(f"| {label(scene)} | {w}x{h} | {data.num_triangles:,} | " + " | ".join(f"{t:.3f}" for t in with_i)
                     + " | " + " | ".join(f"{t:.3f}" for t in without)
                     + f" | {with_i[1] / with_i[0]:.2f} | {with_i[0] / without[2]:.3f} | {paper_ratio} | {paper_insect} |")
    return "\n".join(lines)


def breakdown_markdown(run):
    """Where each render's time goes: median of each phase over the runs (harness.time_core_render),
    and the core's counters of the last run."""
    phases = ("build", "bvh", "setup", "tracing", "film")
    lines = ["| integrator | scene | insect | mode | seconds | build | BVH | spectral setup | tracing | film + passes | "
             "spectral share | rays (M) | Mrays/s (tracing) | spectral |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for job, stats in run.core_stats.items():
        scene, insect, mode, integrator = job
        medians = {p: harness.median([r[p] for r in run.core_phases[job]]) for p in phases}
        rays = sum(stats[k] for k in ("primary_rays", "shadow_rays", "secondary_rays"))
        lines.append(f"| {integrator} | {scene} | {'yes' if insect else 'no'} | {mode} | "
                     f"{run.seconds(scene, insect, mode, integrator):.3f} | "
                     + " | ".join(f"{medians[p]:.3f}" for p in phases)
                     + f" | {stats['spectral_share']:.3f} | {rays / 1e6:.2f} | {rays / max(medians['tracing'], 1e-9) / 1e6:.1f} "
                     f"| {stats['spectral']} |")
    return "\n".join(lines)


def command_markdown(run):
    lines = ["| file | `blender -b -E MORPHO -f 1` wall | export | BVH | Done-line render | "
             "core, Python-driven (hybrid, the file's integrator) | (Build + Render) / Python |", "|---|---|---|---|---|---|---|"]
    for (scene, insect), c in run.command.items():
        integrator = str(run.data[scene, insect].settings.get("integrator", "path"))
        if integrator not in run.args.integrators:
            continue
        python = run.seconds(scene, insect, "hybrid", integrator)
        lines.append(f"| {blend_path('', scene, insect).name} | {c['wall']:.2f} | {c.get('export', 0):.3f} | "
                     f"{c.get('bvh', 0):.3f} | {c['render']:.3f} | {python:.3f} | "
                     f"{(c.get('build', 0) + c['render']) / python:.2f} |")
    return "\n".join(lines)


def cycles_markdown(run):
    lines = ["| scene | Morpho spp / noise | Cycles noise at equal spp | Cycles spp for Morpho's noise | "
             "insect | Morpho F12 (hybrid) | Cycles, noise-matched | Cycles, equal spp | Cycles matched / Morpho |",
             "|---|---|---|---|---|---|---|---|---|"]
    for scene, c in run.cycles.items():
        for insect in (True, False):
            lines.append(f"| {scene} | {c['morpho_samples']} / {c['morpho_noise']:.4f} | {c['cycles_noise']:.4f} | "
                         f"{c['matched_samples']} | {'yes' if insect else 'no'} | {c['morpho_f12', insect]:.2f} | "
                         f"{c['cycles', insect]:.2f} | {c['cycles_equal_samples', insect]:.2f} | "
                         f"{c['cycles', insect] / c['morpho_f12', insect]:.2f} |")
    return "\n".join(lines)


def floor_lines(run):
    """The issue's floor on Table 1: Fig. 2a hybrid with the insect / rgb without it <= 1.10, with
    each integrator (issue 10: now with global illumination too)."""
    lines = []
    for integrator in run.args.integrators:
        for scene in run.args.scenes:
            if integrator not in scene_integrators(scene, run.args.integrators):
                continue
            # The floor on CPU seconds (user + system of this process, both render threads): on
            # the shared machine wall seconds also time the other jobs; the wall ratio beside it.
            wall = run.seconds(scene, True, "hybrid", integrator) / run.seconds(scene, False, "rgb", integrator)
            ratio = run.cpu_seconds(scene, True, "hybrid", integrator) / run.cpu_seconds(scene, False, "rgb", integrator)
            verdict = (f" (floor <= {RATIO_FLOOR:.2f}: {'met' if ratio <= RATIO_FLOOR else 'NOT met'})"
                       if scene in FLOOR_SCENES else "")
            phases = {m: {p: harness.median([r[p] for r in run.core_phases[scene, i, m, integrator]])
                          for p in ("tracing", "film")} for m, i in (("hybrid", True), ("rgb", False))}
            tracing = phases["hybrid"]["tracing"] / phases["rgb"]["tracing"]
            lines.append(f"- {integrator}, {scene}: hybrid with insect / rgb without = {ratio:.3f} CPU{verdict}, "
                         f"{wall:.3f} wall; tracing "
                         f"only: {tracing:.3f}; film + passes {phases['hybrid']['film']:.3f} s vs "
                         f"{phases['rgb']['film']:.3f} s" + spectral_beside_untextured(run, scene, integrator))
    return "\n".join(lines)


def spectral_beside_untextured(run, scene, integrator):
    """For a textured figure: its spectral / hybrid (CPU, with the insect) beside its untextured
    figure's, when both were measured."""
    base = TEXTURED.get(scene)
    if base is None:
        return ""

    def ratio(name):
        return run.cpu_seconds(name, True, "spectral", integrator) / run.cpu_seconds(name, True, "hybrid", integrator)
    text = f"; spectral / hybrid {ratio(scene):.3f} CPU"
    if base in run.args.scenes:
        text += f" (untextured {base}: {ratio(base):.3f})"
    return text


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--scenes", nargs="+", default=list(PAPER) + list(TEXTURED))
    parser.add_argument("--scenes-dir", default=str(harness.BUILD_DIR / "scenes"))
    parser.add_argument("--work-dir", default=str(harness.BUILD_DIR / "bench"))
    parser.add_argument("--runs", type=int, default=3, help="core renders per configuration (median)")
    parser.add_argument("--integrators", nargs="+", default=list(INTEGRATORS), choices=INTEGRATORS)
    parser.add_argument("--blender-runs", type=int, default=1, help="Blender renders per file (median)")
    parser.add_argument("--samples", type=int, help="override the scenes' samples per pixel")
    parser.add_argument("--no-cycles", action="store_true")
    parser.add_argument("--no-blender-command", action="store_true")
    parser.add_argument("--csv", default=str(ROOT / "docs" / "table1.csv"))
    parser.add_argument("--update-docs", action="store_true")
    args = parser.parse_args()
    sys.path.insert(0, str(harness.BUILD_DIR / "python"))
    import morpho_core

    load_before = harness.load_average()
    ensure_scenes(args.scenes_dir, args.scenes)
    run = Table1Run(morpho_core, args)
    run.dump()
    run.time_core()
    if not args.no_blender_command:
        run.time_blender_command()
    if not args.no_cycles:
        run.time_cycles()
    load_after = harness.load_average()

    write_csv(args.csv, run.csv_rows())
    notes = (f"Run {datetime.date.today()}, {harness.machine_description()}; load average "
             f"{load_before[0]:.2f} before, {load_after[0]:.2f} after (1-minute). Core renders: median of "
             f"{args.runs} interleaved runs; Blender renders: median of {args.blender_runs}.")
    titles = {"whitted": "Table 1, the paper's Whitted tracer (max depth 6), seconds",
              "path": "Table 1 with global illumination: the path integrator (8 bounces of every kind), seconds"}
    sections = [(titles[g], table_markdown(run, g)) for g in args.integrators]
    sections.append(("Where the time goes", breakdown_markdown(run)))
    if run.command:
        sections.append(("Whole command", command_markdown(run)))
    if run.cycles:
        sections.append(("Cycles", cycles_markdown(run)))
    text = "\n\n".join(f"{title}:\n\n{body}" for title, body in sections) + "\n\n" + floor_lines(run) + "\n\n" + notes
    print(text)
    print(f"wrote {args.csv}")
    if args.update_docs:
        replace_block(ROOT / "docs" / "PERFORMANCE.md", "table1", text, heading="## Table 1 (Dong et al. 2006)")


if __name__ == "__main__":
    main()
