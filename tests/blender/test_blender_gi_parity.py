"""Global illumination against Cycles, in the same Blender, on the scenes of blend_scenes/ built
small (scripts/gi_parity_cases.py): the Cornell box (Diffuse walls, a Glossy GGX sphere, an area
light and an emissive panel), the interior lit through a window by a sun and the sky, Fig. 2a
without the insect (Cycles cannot render the thin film) and textured Fig. 2a without the insect
(leaf and petal images with alpha cut-outs, a tangent-space normal map, the procedural HDR world
with its sun disc: importance-sampled), all path traced with 8 bounces of every kind; Cycles with
light threshold 0, no clamps, Filter Glossy 0, caustics, no denoising, no adaptive sampling.

Floor (issue 10): per-block means within 2 % at the 90th percentile, on a 4 x 4 grid per channel;
for the textured scene issue 11's 3 % (whole textured scenes, p90).
These renders are noisy (a few hundred samples at 64 x 64), so the floor applies to the error
beyond twice the measured noise of both renders (gi_parity_checks.py); each assertion message
states the raw p90 error, the noise and the excess. `make bench-gi` checks the 2 % on converged
renders. Cycles' renders are cached in build/test_cache/gi_parity (keyed by the scene scripts,
the case script and Blender's version), so only the first run pays for them.

Measured (2 x 128 spp Morpho and Cycles): see docs/BLENDER.md, "Checked against Cycles".
"""
import numpy as np
import pytest

import gi_parity_checks
import harness
import parity_checks

CASES = ("cornell", "interior", "fig2a_no_insect", "fig2a_textured_no_insect")
BLOCKS = (4, 4)
TOLERANCE = 0.02       # the floor, p90 over blocks
TEXTURED_TOLERANCE = {"fig2a_textured_no_insect": 0.03}   # issue 11: whole textured scenes
SIGMAS = 2.0           # noise allowance per block
MAX_EXCESS = 0.06      # no single block far off, whatever the percentile says
CACHE = harness.BUILD_DIR / "test_cache" / "gi_parity"


@pytest.fixture(scope="module")
def gi(tmp_path_factory):
    out = tmp_path_factory.mktemp("gi_parity")
    results, _ = harness.run_script("gi_parity_cases.py", out, CACHE, timeout=1200)
    return out, results


def pairs(out, results, case, variant=None):
    errors = results[case]["errors"]
    assert not errors, f"{case}: render failed: {errors}"
    load = lambda engine: tuple(np.load(out / f"{case}_{engine}_{seed}.npy") for seed in (0, 1))  # noqa: E731
    return load("cycles"), load(f"{variant}_morpho" if variant else "morpho")


def fails_the_floor(report, case):
    return report.p90_excess > TEXTURED_TOLERANCE.get(case, TOLERANCE) or report.max_excess > MAX_EXCESS


@pytest.mark.parametrize("case", CASES)
def test_path_traced_scene_matches_cycles_per_block(gi, case):
    out, results = gi
    cycles, morpho = pairs(out, results, case)
    assert results[case]["integrator"] == "PATH" and results[case]["bounces"] == 8
    for image in morpho:
        assert np.isfinite(image).all()
    report = gi_parity_checks.compare_noisy_blocks(cycles, morpho, BLOCKS, SIGMAS)
    floor = TEXTURED_TOLERANCE.get(case, TOLERANCE)
    summary = (f"{case}: p90 error {report.p90_error:.2%}, noise p90 {report.p90_noise:.2%}, p90 excess over "
               f"{SIGMAS:g} sigma {report.p90_excess:.2%} (floor {floor:.0%}), max excess {report.max_excess:.2%}, "
               f"Morpho/Cycles {report.mean_ratio:.4f}; worst (row, col, ch, Cycles, Morpho, sigma): {report.worst}")
    print(summary)
    if fails_the_floor(report, case):
        image = parity_checks.write_comparison(out, case, 0.5 * (cycles[0] + cycles[1]), 0.5 * (morpho[0] + morpho[1]))
        pytest.fail(f"{summary}; see {image}")
    assert report.compared >= 18, "too few lit blocks to compare"   # Fig. 2a: the plant covers 20 of 48


def test_the_gi_check_catches_a_5_percent_error_and_missing_bounce_light(gi):
    """The statistical tolerance is tight enough: 5 % more light, or the Cornell box without its
    indirect light (Cycles at max bounces 0 would be darker by far more), fails."""
    out, results = gi
    cycles, morpho = pairs(out, results, "cornell")
    same = gi_parity_checks.compare_noisy_blocks(cycles, cycles, BLOCKS, SIGMAS)
    assert same.p90_excess == 0.0
    brighter = tuple(image * np.float32(1.05) for image in cycles)
    assert gi_parity_checks.compare_noisy_blocks(cycles, brighter, BLOCKS, SIGMAS).p90_excess > TOLERANCE
    # Only the directly lit part: the ceiling (top row of blocks) is lit by bounced light only.
    direct_only = tuple(image.copy() for image in cycles)
    for image in direct_only:
        image[: image.shape[0] // 4] *= np.float32(0.5)
    assert gi_parity_checks.compare_noisy_blocks(cycles, direct_only, BLOCKS, SIGMAS).max_excess > MAX_EXCESS


def test_the_textured_check_sees_the_alpha_cut_outs_and_the_hdr_world(gi):
    """Textured Fig. 2a rendered by Morpho with the leaves' and petals' Alpha unlinked (opaque
    cards: no cut-outs, no transparent shadows), or with the HDR replaced by a grey world, fails
    the textured floor against Cycles' picture of the real scene."""
    out, results = gi
    case = "fig2a_textured_no_insect"
    assert results[case]["variants"] == ["no_alpha", "no_hdr"]
    for variant in results[case]["variants"]:
        cycles, changed = pairs(out, results, case, variant)
        report = gi_parity_checks.compare_noisy_blocks(cycles, changed, BLOCKS, SIGMAS)
        assert fails_the_floor(report, case), (variant, report.p90_excess, report.max_excess)
