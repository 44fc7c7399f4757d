"""`make bench-accuracy`: time against CIEDE2000 error for every way Morpho can treat the
spectral part, on each Table 1 scene (never a CI pass/fail).

    /usr/bin/python3 bench/accuracy.py [--runs 3] [--scenes fig1 fig2a fig2b fig2a_textured fig2b_textured
        test_card_hdr] [--integrators whitted path] [--path-scale 0.5] [--path-runs 1] [--update-docs]

Both integrators: the paper's Whitted tracer (max depth 6) and the path integrator (global
illumination with the scenes' 8 bounces; a shorter list of configurations, at --path-scale of
the resolution: every render traces 8 bounces). Each has its own reference, rendered by itself.
The scenes lit by an HDR sun (the textured figures and test_card_hdr, table1.PATH_ONLY) only with
the path integrator: the Whitted tracer's cosine samples of the world never find the sun.

Reference: full spectral mode, 401 sampled bins (1 nm over 380-780 nm), the scene's samples,
seed 0. Every test render uses the same samples and seed, so pixel positions and light samples
are the same as the reference's and their noise cancels in the difference: what remains is the
spectral error (and, for hero, its wavelength noise). Convergence is shown twice: the reference
at 2x the samples (its own noise level), and the errors of a few configurations at 2x the
samples against that reference (they must not move). Hero (stochastic wavelengths) is also run
at k x the samples; there, the reference is spectral 81 bins at k x the samples (its own error
against the 401-bin reference is printed beside it).

Errors: `metrics.image_delta_e` (mean, p95, max) over all pixels and over the spectral pixels
(the hybrid render's spectral_mask > 0.5). Time: harness.time_core_render (core Scene build +
BVH + spectral setup + tracing), median of --runs interleaved runs.
Writes docs/accuracy.csv and docs/accuracy.png (bench/accuracy_chart.py), the Pareto front
marked, and with --update-docs the generated block of docs/PERFORMANCE.md.
"""
import argparse
import csv
import datetime
import math
import pathlib

import numpy as np
import sys
from dataclasses import dataclass, field

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))

import bench_harness as harness  # noqa: E402
import scene_io  # noqa: E402
import table1  # noqa: E402
from docs_block import replace_block  # noqa: E402
from metrics import image_delta_e, reference_white  # noqa: E402
from pareto import fastest_at_least_as_accurate, pareto_front  # noqa: E402

ROOT = harness.ROOT
REFERENCE_SPECTRAL = {"representation": "sampled", "samples": 401}
PROXY_SPECTRAL = {"representation": "sampled", "samples": 81}
CSV_COLUMNS = ("scene", "integrator", "label", "family", "mode", "spectral", "spp", "seconds", "de_mean", "de_p95", "de_max",
               "de_spectral_mean", "de_spectral_p95", "de_spectral_max", "spectral_share", "pareto",
               "pareto_spectral", "reference")


# The core's defaults (core/render/spectral_basis.h SpectralSettings) and the fields each
# representation reads: two settings dicts that render the same compare equal.
CORE_SPECTRAL_DEFAULTS = {"representation": "sampled", "samples": 16, "fourier_terms": 8, "max_spikes": 16,
                          "lambda_min_nm": 380.0, "lambda_max_nm": 780.0, "film_samples_per_bin": 1,
                          "tolerance": 0.5}
_FIELDS = {"sampled": ("samples", "film_samples_per_bin"), "hero": ("samples",),
           "composite": ("fourier_terms", "max_spikes"), "auto": ("tolerance",)}


def canonical_spectral(spectral):
    """The spectral settings as the core will read them, only the fields that matter."""
    full = dict(CORE_SPECTRAL_DEFAULTS, **(spectral or {}))
    fields = ("representation", "lambda_min_nm", "lambda_max_nm") + _FIELDS.get(full["representation"], ())
    return tuple((k, float(full[k]) if isinstance(full[k], (int, float)) else full[k]) for k in fields)


INTEGRATORS = ("whitted", "path")


@dataclass
class Config:
    mode: str
    spectral: dict = None       # None: the core's default (RGB modes ignore it)
    label: str = ""
    family: str = ""
    samples_factor: int = 1     # x the scene's samples per pixel
    role: str = "chart"         # chart | reference | check (convergence, not plotted)

    def key(self):
        spectral = () if self.mode.startswith("rgb") else canonical_spectral(self.spectral)
        return (self.mode, spectral, self.samples_factor)


@dataclass
class Measured:
    config: Config
    seconds: float = float("nan")
    spp: int = 0
    de: dict = field(default_factory=dict)
    de_spectral: dict = field(default_factory=dict)
    share: float = 0.0
    description: str = ""
    reference: str = ""
    pareto: bool = False
    pareto_spectral: bool = False


def representation_configs(mode):
    hero = {"representation": "hero", "samples": 4}
    configs = [Config(mode, hero, f"{mode} hero 4", f"{mode} hero")]
    configs += [Config(mode, {"representation": "sampled", "samples": n}, f"{mode} sampled {n}", f"{mode} sampled")
                for n in (4, 8, 16, 32, 81)]
    configs += [Config(mode, {"representation": "composite", "fourier_terms": m, "max_spikes": 16},
                       f"{mode} composite M={m}", f"{mode} composite") for m in (4, 8, 16)]
    configs.append(Config(mode, {"representation": "auto"}, f"{mode} auto", "auto"))
    return configs


def reference_and_rgb():
    """The head of every chart: the 1 nm reference, then plain rgb."""
    return [Config("spectral", REFERENCE_SPECTRAL, "spectral sampled 401 (reference)", "spectral sampled",
                   role="reference"),
            Config("rgb", None, "rgb (3 wavelengths)", "rgb")]


def with_scene_defaults(configs, default_spectral):
    """`configs` plus the scene's own spectral settings (Table 1's) in hybrid and spectral mode,
    where they are not already in the list."""
    if default_spectral:
        for mode in ("hybrid", "spectral"):
            scene_default = Config(mode, dict(default_spectral), f"{mode} (scene settings)", f"{mode} sampled")
            if all(c.key() != scene_default.key() for c in configs):
                configs.append(scene_default)
    return configs


def path_configs(default_spectral=None):
    """The path integrator's chart: fewer points than the Whitted tracer's (each render traces
    8 bounces), the reference first, then rgb and the cheap-to-accurate range of each family."""
    configs = reference_and_rgb()
    for mode in ("hybrid", "spectral"):
        configs += [Config(mode, {"representation": "sampled", "samples": n}, f"{mode} sampled {n}", f"{mode} sampled")
                    for n in (8, 16, 32)]
        configs.append(Config(mode, {"representation": "hero", "samples": 4}, f"{mode} hero 4", f"{mode} hero"))
        configs.append(Config(mode, {"representation": "composite", "fourier_terms": 8, "max_spikes": 16},
                              f"{mode} composite M=8", f"{mode} composite"))
    configs.append(Config("hybrid", {"representation": "auto"}, "hybrid auto", "auto"))
    return with_scene_defaults(configs, default_spectral)


def chart_configs(hero_factors=(2, 4, 8), default_spectral=None):
    """Every configuration of the Whitted tracer's chart, the reference first. `default_spectral`:
    the scene's own spectral settings (Table 1's), added when they are not already in the list."""
    configs = reference_and_rgb() + [Config("rgb_integrated", None, "rgb_integrated", "rgb")]
    configs += representation_configs("hybrid") + representation_configs("spectral")
    configs.append(Config("hybrid", REFERENCE_SPECTRAL, "hybrid sampled 401", "hybrid sampled"))
    for factor in hero_factors:
        for mode in ("hybrid", "spectral"):
            configs.append(Config(mode, {"representation": "hero", "samples": 4}, f"{mode} hero 4, {factor}x spp",
                                  f"{mode} hero", samples_factor=factor))
    return with_scene_defaults(configs, default_spectral)


def check_configs(default_spectral, integrator="whitted"):
    """Configurations rendered again at 2x the samples against the 2x reference."""
    spectral = dict(default_spectral or {"representation": "sampled", "samples": 16})
    checks = [Config("rgb", None, "rgb (3 wavelengths)", role="check", samples_factor=2),
              Config("hybrid", spectral, "hybrid (scene settings)", role="check", samples_factor=2),
              Config("hybrid", {"representation": "auto"}, "hybrid auto", role="check", samples_factor=2),
              Config("spectral", spectral, "spectral (scene settings)", role="check", samples_factor=2)]
    return checks if integrator == "whitted" else checks[1:2]


def find(measured, mode, spectral, factor=1):
    key = Config(mode, spectral, samples_factor=factor).key()
    return next((m for m in measured if m.config.key() == key), None)


class SceneAccuracy:
    """All measurements of one scene with one integrator: reference, chart points, convergence
    checks. The path integrator renders with the scene's Light Paths (8 bounces), the Whitted
    tracer with its max depth."""

    def __init__(self, core, name, data, runs, hero_factors, ladder_runs=None, integrator="whitted", bias_factors=()):
        self.core, self.name, self.data, self.runs = core, name, data, runs
        self.bias_factors = sorted(bias_factors) if integrator == "path" else []
        self.bias = []         # (factor, spp, {label: dE over the spectral pixels}, reference noise, seconds)
        self.integrator = integrator
        self.ladder_runs = ladder_runs or runs
        self.samples = int(data.settings.get("samples", 16))
        self.default_spectral = dict(data.settings.get("spectral") or {"representation": "sampled", "samples": 16})
        self.configs = (chart_configs(hero_factors, self.default_spectral) if integrator == "whitted"
                        else path_configs(self.default_spectral))
        self.references = {}   # samples factor -> (combined image, label)
        self.mask = None
        self.measured = []
        self.checks = []

    def settings(self, config):
        return harness.core_settings(self.data, config.mode, config.spectral, seed=0,
                                     samples=self.samples * config.samples_factor, integrator=self.integrator)

    def render(self, config, **overrides):
        return harness.time_core_render(self.core, self.data, dict(self.settings(config), **overrides))

    def reference_for(self, factor):
        """The combined image every render at `factor` x samples is compared with."""
        if factor not in self.references:
            spectral = REFERENCE_SPECTRAL if factor <= 2 else PROXY_SPECTRAL
            label = f"spectral sampled {spectral['samples']} at {factor}x spp"
            _, result = self.render(Config("spectral", spectral, samples_factor=factor))
            self.references[factor] = (result["combined"], label)
        return self.references[factor]

    def errors(self, result, factor):
        reference, label = self.reference_for(factor)
        combined = result["combined"]
        return image_delta_e(combined, reference), image_delta_e(combined, reference, mask=self.mask), label

    def run(self):
        reference_config = self.configs[0]
        seconds, result = self.render(reference_config)  # timed once: the slowest point
        self.references[1] = (result["combined"], "spectral sampled 401")
        mask_config = Config("hybrid", self.default_spectral)
        _, hybrid = self.render(mask_config, hybrid_passes=True)  # the mask is one of the hybrid passes
        self.mask = hybrid["spectral_mask"] > 0.5 if hybrid["spectral_mask"] is not None else None
        self.measured = [Measured(c, spp=self.samples * c.samples_factor) for c in self.configs]
        first = self.measured[0]
        first.seconds, first.reference = seconds, "itself"
        self._fill(first, result)
        timed = self.measured[1:]

        def keep(index, run, result):
            if run == 0:
                self._fill(timed[index], result)

        # The hero ladder (k x the samples) is far from the front and k times as slow: timed
        # ladder_runs times, the rest runs times.
        main = [i for i, m in enumerate(timed) if m.config.samples_factor == 1]
        ladder = [i for i, m in enumerate(timed) if m.config.samples_factor != 1]
        for indices, runs in ((main, self.runs), (ladder, self.ladder_runs)):
            times = harness.interleaved([timed[i].config for i in indices], runs, self.render,
                                        lambda index, run, result: keep(indices[index], run, result))
            for index, i in enumerate(indices):
                timed[i].seconds = harness.median(times[index])
        for config in check_configs(self.default_spectral, self.integrator):
            _, result = self.render(config)
            m = Measured(config, spp=self.samples * config.samples_factor)
            self._fill(m, result)
            self.checks.append(m)
        self._mark_pareto()
        if self.bias_factors and self.mask is not None and self.mask.any():
            self.run_bias()

    def run_bias(self):
        """The hybrid error on the spectral pixels where the noise has gone (the path integrator).

        At the chart's samples the hybrid and the spectral render share the seed but not every
        random decision (Russian roulette and lobe choices follow each mode's own throughput), so
        their difference is mostly noise of two stochastic renders. Noise only adds to the mean
        dE in expectation (E|b + n| >= |b| for zero-mean n, Jensen), so the error at more samples
        is an upper bound of the bias that falls to it: measured here at each --bias-factors x
        the samples, on the bounding box of the spectral pixels only (region render: same pixels,
        same per-pixel seeds as the whole frame), Lab relative to the whole frame's white. The
        reference's own noise is shown at the first factor: the 401-bin reference rendered with
        seed 1 against seed 0 (what two independent renders differ by; the shared seed takes part
        of it out of the hybrid's difference)."""
        ys, xs = np.nonzero(self.mask)
        y0, y1 = int(ys.min()), int(ys.max()) + 1
        if self.data.settings.get("rows_bottom_up", False):
            y0, y1 = self.mask.shape[0] - y1, self.mask.shape[0] - y0  # the region is in render rows, top first
        region = [int(xs.min()), y0, int(xs.max()) + 1, y1]
        # A region render returns the region's pixels only (result["region"] says where they sit):
        # the spectral pixels' mask cropped to the same box, in image rows.
        mask = self.mask[int(ys.min()):int(ys.max()) + 1, int(xs.min()):int(xs.max()) + 1]
        white = reference_white(self.references[1][0])
        chart = [m for m in self.measured if m.config.role in ("chart", "reference")]
        configs = [Config("hybrid", self.default_spectral, "hybrid (scene settings)")]
        auto, scene_default = find(chart, "hybrid", {"representation": "auto"}), find(chart, "hybrid", self.default_spectral)
        auto_chose = auto.description.split(",")[0].removeprefix("auto: ") if auto else None
        if auto is not None and (scene_default is None or auto_chose != scene_default.description):  # else: same image
            configs.append(Config("hybrid", {"representation": "auto"}, "hybrid auto"))
        for factor in self.bias_factors:
            spp = self.samples * factor
            overrides = {"samples": spp, "region": region}
            reference_config = Config("spectral", REFERENCE_SPECTRAL)
            seconds, reference = self.render(reference_config, **overrides)
            rendered = np.abs(np.asarray(reference["combined"])[..., :3]).sum(axis=-1) > 0.0
            if rendered.shape != mask.shape:
                raise RuntimeError(f"{self.name}: the region render is {rendered.shape}, its mask {mask.shape}")
            if rendered[mask].mean() < 0.99:
                raise RuntimeError(f"{self.name}: the region {region} misses the spectral pixels")
            noise = float("nan")
            if factor == self.bias_factors[0]:  # once: the most expensive render of the bench
                _, other_seed = self.render(reference_config, seed=1, **overrides)
                noise = image_delta_e(other_seed["combined"], reference["combined"], mask=mask, white=white)["mean"]
            errors = {}
            for config in configs:
                _, result = self.render(config, **overrides)
                errors[config.label] = image_delta_e(result["combined"], reference["combined"], mask=mask,
                                                     white=white)
            self.bias.append((factor, spp, errors, noise, seconds, region))
            print(f"{self.name}: bias check at {spp} spp over {region}: "
                  + ", ".join(f"{k} {v['mean']:.3f}" for k, v in errors.items()) + f"; reference noise {noise:.3f}",
                  flush=True)

    def _fill(self, m, result):
        m.de, m.de_spectral, m.reference = self.errors(result, m.config.samples_factor)
        m.share = result["stats"]["spectral_share"]
        m.description = result["stats"]["spectral"]

    def _mark_pareto(self):
        chart = [m for m in self.measured if m.config.role in ("chart", "reference")]
        for attribute, flag in (("de", "pareto"), ("de_spectral", "pareto_spectral")):
            points = [(m.seconds, getattr(m, attribute).get("mean", 0.0)) for m in chart]
            for i in pareto_front(points):
                setattr(chart[i], flag, True)

    def reference_convergence(self):
        """Change of the reference from S to 2S samples: (all pixels, spectral pixels)."""
        twice, _ = self.reference_for(2)
        once, _ = self.references[1]
        return image_delta_e(twice, once), image_delta_e(twice, once, mask=self.mask)


def csv_rows(scene_results):
    rows = []
    for scene in scene_results:
        for m in scene.measured + scene.checks:
            rows.append({"scene": scene.name, "integrator": scene.integrator, "label": m.config.label, "family": m.config.family or m.config.role,
                         "mode": m.config.mode, "spectral": m.description, "spp": m.spp,
                         "seconds": f"{m.seconds:.4f}" if m.seconds == m.seconds else "",
                         **{f"de_{k}": f"{m.de.get(k, 0.0):.4f}" for k in ("mean", "p95", "max")},
                         **{f"de_spectral_{k}": f"{m.de_spectral.get(k, 0.0):.4f}" for k in ("mean", "p95", "max")},
                         "spectral_share": f"{m.share:.4f}", "pareto": int(m.pareto),
                         "pareto_spectral": int(m.pareto_spectral), "reference": m.reference})
        for factor, spp, errors, noise, seconds, region in scene.bias:
            for label, de in errors.items():
                rows.append({"scene": scene.name, "integrator": scene.integrator, "label": f"{label}, bias check",
                             "family": "bias", "mode": "hybrid", "spectral": "", "spp": spp, "seconds": "",
                             **{f"de_{k}": "" for k in ("mean", "p95", "max")},
                             **{f"de_spectral_{k}": f"{de[k]:.4f}" for k in ("mean", "p95", "max")},
                             "spectral_share": "", "pareto": 0, "pareto_spectral": 0,
                             "reference": f"spectral sampled 401 at {spp} spp, region {region}"
                                          + (f"; its seed-1 noise {noise:.4f}" if noise == noise else "")})
    return rows


# integrator -> (block of docs/PERFORMANCE.md, its heading when the block is new)
DOCS_BLOCKS = {"whitted": ("accuracy", "## Speed vs accuracy"),
               "path": ("accuracy_path", "## Speed vs accuracy with global illumination (the path integrator)")}


def kept_rows(path, integrators):
    """The rows of an existing CSV for the integrators not measured now (a run of one integrator
    keeps the other's in the CSV and the chart); rows without an integrator are the Whitted
    tracer's (older CSVs)."""
    path = pathlib.Path(path)
    if not path.exists():
        return []
    with open(path, newline="") as f:
        rows = [dict(r, integrator=r.get("integrator") or "whitted") for r in csv.DictReader(f)]
    return [{k: r.get(k, "") for k in CSV_COLUMNS} for r in rows if r["integrator"] not in integrators]


def write_csv(path, rows):
    with open(path, "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=CSV_COLUMNS, lineterminator="\n")
        writer.writeheader()
        writer.writerows(rows)


def hero_to_match(ladder, target):
    """Where a hero configuration reaches `target` error: ladder = [(spp, seconds, error)] of its
    runs at 1x, 2x, ... samples. The first measured point at or below the target, else an
    extrapolation from the last doubling (error ~ spp^slope, seconds ~ spp): (spp, seconds,
    measured?) or None when the error did not fall."""
    ladder = sorted(ladder)
    for spp, seconds, error in ladder:
        if error <= target:
            return spp, seconds, True
    if len(ladder) < 2:
        return None
    (s1, _, e1), (s2, t2, e2) = ladder[-2], ladder[-1]
    if not (e2 < e1 and e2 > 0.0 and target > 0.0):
        return None
    slope = math.log(e2 / e1) / math.log(s2 / s1)
    spp = s2 * (target / e2) ** (1.0 / slope)
    return spp, t2 * spp / s2, False


def floors(scene):
    """Floors 2 and 3 of the issue for the scene's own hybrid settings and for auto, hero's
    samples to match them, and where auto lies against the Pareto front."""
    chart = [m for m in scene.measured if m.config.role in ("chart", "reference")]
    hybrid = find(chart, "hybrid", scene.default_spectral)
    auto = find(chart, "hybrid", {"representation": "auto"})
    spectral = [s for s in chart if s.config.mode == "spectral"]
    hero = [s for s in spectral if (s.config.spectral or {}).get("representation") == "hero"]
    lines = []
    for name, m in (("hybrid (scene settings)", hybrid), ("hybrid auto", auto)):
        if m is None:
            continue
        lines.append(f"- {scene.name}, {scene.integrator}, {name} ({m.description}), {m.seconds:.3f} s:")
        for attribute, where in (("de", "all pixels"), ("de_spectral", "spectral pixels")):
            error = getattr(m, attribute).get("mean", 0.0)
            best = fastest_at_least_as_accurate([(s.seconds, getattr(s, attribute).get("mean", 0.0)) for s in spectral],
                                                error)
            text = f"  - {where}: mean dE2000 {error:.3f} (floor <= 0.5: {'met' if error <= 0.5 else 'NOT met'}); "
            if best is None:
                text += "no full-spectral configuration is as accurate"
            else:
                s = spectral[best]
                text += (f"fastest full-spectral configuration as accurate: {s.config.label} (dE "
                         f"{getattr(s, attribute)['mean']:.3f}, {s.seconds:.3f} s) = {s.seconds / m.seconds:.2f}x the "
                         f"hybrid time (hybrid faster: {'met' if s.seconds > m.seconds else 'NOT met'}; paper 14.7x)")
            match = hero_to_match([(h.spp, h.seconds, getattr(h, attribute).get("mean", 0.0)) for h in hero], error)
            if match is not None:
                spp, seconds, measured = match
                text += (f"; spectral hero 4 {'reaches' if measured else 'would reach'} it at "
                         f"{'' if measured else '~'}{spp:.0f} spp, {seconds:.1f} s = {seconds / m.seconds:.0f}x"
                         f"{'' if measured else ' (extrapolated from its last doubling)'}")
            lines.append(text)
    for factor, spp, errors, noise, seconds, region in scene.bias:
        for label, de in errors.items():
            lines.append(f"- {scene.name}, {scene.integrator}, {label}, spectral pixels at {spp} spp (bias check, "
                         f"{factor}x the samples): mean dE2000 {de['mean']:.3f} (p95 {de['p95']:.3f}; floor <= 0.5: "
                         f"{'met' if de['mean'] <= 0.5 else 'NOT met'})"
                         + (f"; two independent references there (seed 1 vs 0) differ by {noise:.3f}" if noise == noise
                            else ""))
    if auto is not None:
        for attribute, flag, where in (("de", "pareto", "all pixels"), ("de_spectral", "pareto_spectral", "spectral pixels")):
            points = [(c.seconds, getattr(c, attribute).get("mean", 0.0)) for c in chart]
            best = chart[fastest_at_least_as_accurate(points, getattr(auto, attribute).get("mean", 0.0))]
            verdict = "on the Pareto front" if getattr(auto, flag) else (
                f"off the front: {best.config.label} is as accurate in {best.seconds / auto.seconds:.2f}x its time")
            lines.append(f"- {scene.name}, {scene.integrator}, hybrid auto, {where}: {verdict}")
    return lines


def scene_markdown(scene):
    paths = scene.data.settings
    bounces = ", ".join(f"{k} {paths[k]}" for k in ("max_bounces", "diffuse_bounces", "glossy_bounces",
                                                    "transmission_bounces") if k in paths) or "the core's defaults"
    tracer = (f"path integrator ({bounces})" if scene.integrator == "path" else
              f"Whitted tracer, max depth {paths.get('max_depth')}")
    lines = [f"**{scene.name}, {tracer}**, {scene_io.resolution(scene.data)[0]}x{scene_io.resolution(scene.data)[1]}, "
             f"{scene.samples} spp (x factor where shown), seed 0:", "",
             "| configuration | core reports | spp | seconds | dE mean | p95 | max | spectral px: mean | p95 | max "
             "| share | front |", "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for m in sorted(scene.measured, key=lambda m: m.seconds):
        front = ("all" if m.pareto else "") + (" spectral" if m.pareto_spectral else "")
        lines.append(f"| {m.config.label} | {m.description[:60]} | {m.spp} | {m.seconds:.3f} | "
                     + " | ".join(f"{m.de.get(k, 0):.3f}" for k in ("mean", "p95", "max")) + " | "
                     + " | ".join(f"{m.de_spectral.get(k, 0):.3f}" for k in ("mean", "p95", "max"))
                     + f" | {m.share:.3f} | {front.strip()} |")
    (all_px, spectral_px) = scene.reference_convergence()
    lines += ["", f"Convergence: reference at {scene.samples} vs {2 * scene.samples} spp differs by mean dE "
              f"{all_px['mean']:.3f} (p95 {all_px['p95']:.3f}) over all pixels, {spectral_px['mean']:.3f} on "
              "the spectral pixels (noise, which the same seed cancels); errors at 2x spp against the 2x "
              "reference (all / spectral pixels):"]
    for check in scene.checks:
        once = find(scene.measured, check.config.mode, check.config.spectral)
        before = f"{once.de['mean']:.3f} / {once.de_spectral.get('mean', 0):.3f}" if once else "-"
        lines.append(f"- {check.config.label}: {check.de['mean']:.3f} / {check.de_spectral.get('mean', 0):.3f} "
                     f"(at 1x: {before})")
    if 4 in scene.references or any(f > 2 for f in scene.references):
        proxy = find(scene.measured, "spectral", PROXY_SPECTRAL)
        if proxy:
            lines.append(f"- hero at > 2x spp is compared with spectral 81 bins at the same spp; at 1x that "
                         f"proxy is {proxy.de['mean']:.3f} / {proxy.de_spectral.get('mean', 0):.3f} from the reference")
    lines += [""] + floors(scene)
    return "\n".join(lines)


def scene_datas(args):
    """(name, SceneData) of each scene to measure."""
    if args.core_test_scene:
        sys.path.insert(0, str(ROOT / "tests" / "python"))
        import render_scenes
        from recorded_scene import recorded_scene_data
        yield "gold_bug_test", recorded_scene_data(render_scenes, render_scenes.gold_bug_scene,
                                                   args.core_test_scene, args.core_test_scene)
        return
    table1.ensure_scenes(args.scenes_dir, args.scenes)
    for name in args.scenes:
        blend = table1.blend_path(args.scenes_dir, name, True)
        npz = pathlib.Path(args.work_dir) / "dumps" / f"{blend.stem}.npz"
        harness.dump_scene(blend, npz)
        yield name, scene_io.load_scene_data(npz)[0]


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--scenes", nargs="+", default=list(table1.PAPER) + list(table1.TEXTURED) + ["test_card_hdr"])
    parser.add_argument("--scenes-dir", default=str(harness.BUILD_DIR / "scenes"))
    parser.add_argument("--work-dir", default=str(harness.BUILD_DIR / "bench"))
    parser.add_argument("--runs", type=int, default=3)
    parser.add_argument("--samples", type=int, help="override the scenes' samples per pixel")
    parser.add_argument("--scale", type=float, default=1.0, help="resolution scale (1 = Table 1's)")
    parser.add_argument("--integrators", nargs="+", default=list(INTEGRATORS), choices=INTEGRATORS)
    parser.add_argument("--path-scale", type=float, default=0.5,
                        help="resolution scale of the path integrator's renders (8 bounces each)")
    parser.add_argument("--path-runs", type=int, default=1, help="timed runs of each path-traced configuration")
    parser.add_argument("--bias-factors", type=int, nargs="*", default=[4, 16],
                        help="path integrator: x the samples of the bias check on the spectral pixels (none: skip)")
    parser.add_argument("--hero-factors", type=int, nargs="*", default=[2, 4, 8])
    parser.add_argument("--ladder-runs", type=int, default=1, help="timed runs of the hero k x spp configurations")
    parser.add_argument("--csv", default=str(ROOT / "docs" / "accuracy.csv"))
    parser.add_argument("--png", default=str(ROOT / "docs" / "accuracy.png"))
    parser.add_argument("--update-docs", action="store_true")
    parser.add_argument("--core-test-scene", type=int, metavar="SIZE",
                        help="instead of the .blend scenes, tests/python/render_scenes.py:gold_bug_scene at SIZE^2")
    args = parser.parse_args()
    sys.path.insert(0, str(harness.BUILD_DIR / "python"))
    import morpho_core

    load_before = harness.load_average()
    results = []
    for name, data in scene_datas(args):
        if args.samples:
            data.settings = dict(data.settings, samples=args.samples)
        for integrator in table1.scene_integrators(name, args.integrators):
            scale = args.scale if integrator == "whitted" else args.path_scale
            scaled = data
            if scale != 1.0:
                w, h = scene_io.resolution(data)
                scaled = scene_io.with_resolution(data, max(1, round(w * scale)), max(1, round(h * scale)))
            runs = args.runs if integrator == "whitted" else args.path_runs
            scene = SceneAccuracy(morpho_core, name, scaled, runs, args.hero_factors, args.ladder_runs, integrator,
                                  args.bias_factors)
            scene.run()
            results.append(scene)
            print(scene_markdown(scene), flush=True)
    load_after = harness.load_average()
    rows = kept_rows(args.csv, args.integrators) + csv_rows(results)
    write_csv(args.csv, rows)
    import accuracy_chart
    accuracy_chart.plot(rows, args.png)
    notes = (f"Run {datetime.date.today()}, {harness.machine_description()}; load average {load_before[0]:.2f} "
             f"before, {load_after[0]:.2f} after (1-minute); the machine was shared with other engineers' builds "
             f"and tests. ")
    print(notes)
    print(f"wrote {args.csv} and {args.png}")
    for integrator in args.integrators:
        if integrator == "whitted":
            how = (f"median of {args.runs} interleaved runs ({args.ladder_runs} for hero at k x spp); resolution "
                   f"scale {args.scale:g}.")
        else:
            how = (f"median of {args.path_runs} interleaved runs; resolution scale {args.path_scale:g}; bias checks at "
                   f"{', '.join(f'{f}x' for f in args.bias_factors) or 'none'} the samples on the spectral pixels.")
        text = "\n\n".join(scene_markdown(s) for s in results if s.integrator == integrator) + "\n\n" + notes + how
        print(text)
        if args.update_docs:
            replace_block(ROOT / "docs" / "PERFORMANCE.md", DOCS_BLOCKS[integrator][0], text,
                          heading=DOCS_BLOCKS[integrator][1])

if __name__ == "__main__":
    main()
