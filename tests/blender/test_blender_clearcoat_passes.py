"""The Principled clearcoat in the light passes against Cycles 3.4 in the same Blender
(scripts/clearcoat_pass_cases.py): a clearcoat (Specular 0, so the Glossy passes hold the coat
alone) with a bumped Clearcoat Normal and with the shading normal, under a low sun, direct light
only.

Cycles 3.4 files a clearcoat's Glossy Color as its closure weight, the Principled node's mix
weight (1.0 everywhere here, whatever the Clearcoat: svm_closure.h's bsdf_alloc(weight)): the
0.25 x Clearcoat and the Fresnel at the coat's normal are in the closure's evaluation, so Glossy
Direct holds the coat's whole reflected light. Two cases with Clearcoat below 1: 0.5, and one
from a texture (0.2 + 0.6 x noise, per hit through the core's principled_v1 operation). Morpho did file 0.25 x the Fresnel at the untilted
view cosine as the colour (GlossCol 0.028 x Cycles', GlossDir 37 x); now each of DiffDir, DiffCol,
GlossDir, GlossCol and Combined is within 3 % of Cycles' per block at the 90th percentile (issue
15's floor for passes).

Measured (96 x 64, Cycles 512 spp, Morpho 128 spp, shared machine), block p90 errors with the
Clearcoat Normal: DiffDir 0.24 %, DiffCol 0.01 %, GlossDir 0.20 %, GlossCol 0.00 %, Combined
0.19 % (smooth coat: GlossDir 0.10 %); before the fix GlossCol 98.5 % and GlossDir 6100 % (both
cases). The Principled specular alone: GlossCol 80 %, GlossDir 341 %, Combined 0.19 % while Morpho
filed Fresnel x cspec0 (fixed: its closure weight, as Cycles). Clearcoat 0.5: GlossDir 0.10 %,
GlossCol 0.00 %, Combined 0.21 %; from the texture: GlossDir 0.11 %, GlossCol 0.00 %, Combined
0.22 %; while Morpho filed Clearcoat x the mix weight as the colour: GlossCol 50 % / 58 %,
GlossDir 100 % / 137 % (Combined unchanged).
"""
import numpy as np
import pytest

import harness
import parity_checks
from exr_channels import read_exr_channels

COAT_CASES = ("sun_coat_normal_passes", "sun_coat_smooth_passes", "sun_coat_half_passes", "sun_coat_linked_passes")
PASSES = ("DiffDir", "DiffCol", "GlossDir", "GlossCol", "Combined")
TOLERANCE = 0.03


@pytest.fixture(scope="module")
def renders(tmp_path_factory):
    out = tmp_path_factory.mktemp("clearcoat_passes")
    results, _ = harness.run_script("clearcoat_pass_cases.py", out)
    return out, results


def pass_errors(renders, case):
    """{pass: block p90 error of Morpho against Cycles} for the case."""
    out, results = renders
    assert not results[case]["errors"], results[case]["errors"]
    channels = {engine: read_exr_channels(out / f"{case}_{engine}.exr") for engine in ("cycles", "morpho")}
    errors = {}
    for name in PASSES:
        cycles, morpho = (np.stack([channels[e][f"ViewLayer.{name}.{c}"] for c in "RGB"], axis=-1)
                          for e in ("cycles", "morpho"))
        assert cycles.max() > 1e-3, f"{case}: Cycles' {name} is black: the case tests nothing"
        errors[name] = parity_checks.block_p90(cycles, morpho, parity_checks.BLOCKS)
    print(f"{case}: " + ", ".join(f"{name} {error:.2%}" for name, error in errors.items()))
    return errors


@pytest.mark.parametrize("case", COAT_CASES)
def test_clearcoat_light_passes_match_cycles(renders, case):
    errors = pass_errors(renders, case)
    assert all(error <= TOLERANCE for error in errors.values()), f"{case}: block p90 errors {errors}"


def test_principled_specular_light_passes_match_cycles(renders):
    errors = pass_errors(renders, "sun_specular_passes")
    assert all(error <= TOLERANCE for error in errors.values()), f"block p90 errors {errors}"
