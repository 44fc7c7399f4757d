"""The light passes against Cycles' in the same Blender (issue 15): the Cornell box of
blend_scenes/ (Diffuse walls, a Glossy GGX sphere, an area light, an emissive panel) with every
light pass on, at 0 and at 8 bounces, Morpho's path integrator vs Cycles as a plain NEE + MIS
path tracer (scripts/light_passes_cases.py), both through -F-style multilayer EXRs read back by
oiiotool.

Floor (issue 15): per-block means within 3 % at the 90th percentile (4 x 4 blocks per channel),
applied as in test_blender_gi_parity.py to the error beyond twice the measured noise of both
renders (two seeds each); each message states the raw p90 error and the noise. And Morpho's
passes, as Blender wrote them, sum to its Combined. Cycles' renders are cached in
build/test_cache/light_passes.

Measured (32 x 32, 2 x 32 spp at 0 bounces, 2 x 128 spp at 8; shared machine): every lit pass
has p90 excess 0.00 % over the noise; raw p90 errors at 8 bounces DiffDir 1.7 %, DiffInd 7.9 %
(noise 6.7 %), DiffCol 0.2 %, GlossDir 0.02 %, GlossInd 10.6 % (noise 5.2 %), GlossCol 0.3 %,
Emit 0.00 %, AO 1.5 %; at 0 bounces DiffDir 1.5 %, AO 4.5 % (noise 2.9 %). Morpho / Cycles over
the lit blocks: 0.996, 0.994, 1.000, 1.036, 0.886, 1.000, 0.998, 1.000 (8 bounces).
"""
import numpy as np
import pytest

import gi_parity_checks
import harness
from exr_channels import read_exr_channels

CASES = ("cornell_b0", "cornell_b8")
PASSES = ("DiffDir", "DiffInd", "DiffCol", "GlossDir", "GlossInd", "GlossCol", "TransDir", "TransInd", "TransCol",
          "Emit", "Env", "AO")
BLOCKS = (4, 4)
TOLERANCE = 0.03       # the floor, p90 over blocks
SIGMAS = 2.0
# No single block far off. Under the glossy sphere Combined itself is 3 % below Cycles (0.2625 vs
# 0.2713, block (3, 2) at 8 bounces: the path tracer's GI, not the passes); the same absolute
# shortfall is 11 % of GlossInd there, the pass that holds it. A pass filed under the wrong kind
# or bounce is off by far more (a whole pass's light).
MAX_EXCESS = 0.15
CACHE = harness.BUILD_DIR / "test_cache" / "light_passes"
LAYER = "ViewLayer"


@pytest.fixture(scope="module")
def renders(tmp_path_factory):
    out = tmp_path_factory.mktemp("light_passes")
    results, _ = harness.run_script("light_passes_cases.py", out, CACHE, timeout=1200)
    return out, results


def layer(channels, name, components="RGB"):
    return np.stack([channels[f"{LAYER}.{name}.{c}"] for c in components], axis=-1)


def load(out, results, case):
    assert not results[case]["errors"], results[case]["errors"]
    read = lambda engine, seed: read_exr_channels(out / f"{case}_{engine}_{seed}.exr")  # noqa: E731
    return {engine: (read(engine, 0), read(engine, 1)) for engine in ("cycles", "morpho")}


@pytest.mark.parametrize("case", CASES)
def test_light_passes_match_cycles_per_block(renders, case):
    out, results = renders
    images = load(out, results, case)
    summaries, failures = [], []
    for name in PASSES:
        cycles = tuple(layer(c, name) for c in images["cycles"])
        morpho = tuple(layer(c, name) for c in images["morpho"])
        peak = max(float(np.abs(cycles[0]).max()), float(np.abs(cycles[1]).max()))
        if peak < 1e-6:   # a pass Cycles leaves black (no glass, no world) must be black in Morpho
            assert max(float(np.abs(m).max()) for m in morpho) < 1e-6, f"{case} {name}: Morpho lights a black pass"
            summaries.append(f"{name}: black in both")
            continue
        report = gi_parity_checks.compare_noisy_blocks(cycles, morpho, BLOCKS, SIGMAS)
        summary = (f"{name}: p90 error {report.p90_error:.2%}, noise {report.p90_noise:.2%}, excess "
                   f"{report.p90_excess:.2%}, max excess {report.max_excess:.2%}, ratio {report.mean_ratio:.4f}")
        summaries.append(summary)
        if report.p90_excess > TOLERANCE or report.max_excess > MAX_EXCESS:
            failures.append(f"{summary}; worst {report.worst}")
    print(f"{case}: " + " | ".join(summaries))
    assert not failures, f"{case}: " + " | ".join(failures)
    if results[case]["bounces"] == 0:   # nothing scatters twice
        for name in ("DiffInd", "GlossInd"):
            assert not any(layer(c, name).any() for c in images["morpho"])


@pytest.mark.parametrize("case", CASES)
def test_written_light_passes_sum_to_combined(renders, case):
    """(Direct + Indirect) * Color over the kinds + Emit + Env = Combined, per pixel, as the
    compositor recombines them from the multilayer EXR; measured at most 3e-7 of the peak."""
    out, results = renders
    for channels in load(out, results, case)["morpho"]:
        total = layer(channels, "Emit") + layer(channels, "Env")
        for kind in ("Diff", "Gloss", "Trans"):
            total += (layer(channels, f"{kind}Dir") + layer(channels, f"{kind}Ind")) * layer(channels, f"{kind}Col")
        combined = layer(channels, "Combined")
        worst = float(np.abs(total - combined).max() / combined.max())
        assert worst < 1e-4, f"{case}: passes vs Combined {worst:.2e} of the peak"
