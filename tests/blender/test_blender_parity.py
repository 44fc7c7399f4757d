"""Parity with Cycles, rendered by the same Blender from the same scenes (scripts/parity_cases.py):

- direct light only (Cycles: max bounces 0, no denoiser, CPU, box filter): Morpho's mean linear
  radiance in every image block is within 2 % of Cycles' for Lambertian objects under a sun, a
  point, a spot, each area light shape and a uniform world, and with textured colours (Checker,
  Voronoi, Noise -> Color Ramp: per-hit base colours) under a sun, with a Checker-cut alpha card
  between the sun and the objects (transparent bounces and shadows), and under a procedural HDR
  (an EXR written by the script: sky gradient and a bright sun, importance-sampled; in Cycles it
  lights the scene as its sky plus a sun lamp where its docstring puts the sun); the Principled
  BSDF's lobes as Cycles 3.4's (Burley diffuse, clearcoat with its own normal over a bumped base,
  sheen, specular Fresnel and tint, anisotropy along the default tangent), rough transmission
  and Principled glass with Specular Tint and a saturated Base Color, smooth and rough (its
  reflection coloured by lerp(1, base, tint) and Fresnel-blended per microfacet), at 2 bounces
  (both path tracers);
- textured scenes read from files (an Image Texture PNG, a tangent-space Normal Map PNG): block
  p90 within 3 %;
- silhouettes (transparent film, alpha > 0.5) agree with IoU >= 0.995 for perspective and
  orthographic cameras, every sensor fit, shift and clipping.

A failing case writes <case>_compare.png (Cycles | Morpho | 4 x |difference|) next to the
renders, whose folder the assertion names.
"""
import numpy as np
import pytest

import harness
import parity_checks
from parity_checks import BLOCKS, LIGHT_CASES, SILHOUETTE_CASES, TEXTURED_SCENE_CASES

RADIANCE_TOLERANCE = 0.02
TEXTURED_P90_TOLERANCE = 0.03
IOU_FLOOR = 0.995


@pytest.fixture(scope="module")
def parity(tmp_path_factory):
    out = tmp_path_factory.mktemp("parity")
    # ~4 min on a quiet machine; 10 at load 13 (2 cores shared)
    results, _ = harness.run_script("parity_cases.py", out, timeout=1500)
    return out, results


@pytest.mark.parametrize("case", LIGHT_CASES)
def test_direct_light_matches_cycles_per_block(parity, case):
    out, results = parity
    cycles, morpho = parity_checks.load_pair(out, results, case)
    report = parity_checks.compare_blocks(cycles, morpho, BLOCKS, RADIANCE_TOLERANCE)
    if report.failures:
        image = parity_checks.write_comparison(out, case, cycles, morpho)
        pytest.fail(f"{case}: blocks outside {RADIANCE_TOLERANCE:.0%} of Cycles "
                    f"(row, col, channel, Cycles, Morpho): {report.failures[:8]}; see {image}")
    assert report.compared >= 6, "too few lit blocks to compare"


def test_the_anisotropic_case_sees_anisotropy(parity):
    """Morpho's render of the anisotropic scene with Anisotropic 0 is outside the tolerance of
    Cycles' anisotropic picture: the parity case tests the tangent-aligned lobe."""
    out, results = parity
    cycles, _ = parity_checks.load_pair(out, results, "sun_principled_anisotropic")
    isotropic = np.load(out / "sun_principled_anisotropic_off_morpho.npy")
    assert parity_checks.compare_blocks(cycles, isotropic, BLOCKS, RADIANCE_TOLERANCE).failures


def test_the_hdr_worlds_sun_is_where_its_docstring_says(parity):
    """Cycles under parity_cases.hdr_world (a sky and a 4-degree sun disc painted into the EXR
    towards HDR_SUN) lights the scene as Cycles under the same sky without the disc plus a Blender
    sun lamp towards HDR_SUN (8 degrees across, the disc's irradiance): the image's sun is where
    its docstring says, in Blender's own direction convention (the hdr_world case then compares
    Morpho's lookup of it with Cycles')."""
    out, results = parity
    cycles, _ = parity_checks.load_pair(out, results, "hdr_world")
    assert not results["hdr_sky_sun_lamp"]["errors"], results["hdr_sky_sun_lamp"]["errors"]
    lamp = np.load(out / "hdr_sky_sun_lamp_cycles.npy")
    p90 = parity_checks.block_p90(cycles, lamp, BLOCKS)
    assert p90 <= TEXTURED_P90_TOLERANCE, f"the HDR's sun lights the scene unlike a lamp towards HDR_SUN: block p90 {p90:.2%}"


def test_the_hdr_world_case_sees_a_mirrored_lookup(parity):
    """Morpho reading the HDR mirrored in u (the image's columns reversed: what a lookup with u
    mirrored returns) is outside the tolerance of Cycles' picture."""
    out, results = parity
    cycles, _ = parity_checks.load_pair(out, results, "hdr_world")
    mirrored = np.load(out / "hdr_world_off_morpho.npy")
    assert parity_checks.compare_blocks(cycles, mirrored, BLOCKS, RADIANCE_TOLERANCE).failures


@pytest.mark.parametrize("case", ["world_tinted_glass_smooth", "world_tinted_glass_rough"])
def test_the_tinted_glass_cases_see_the_tint(parity, case):
    """Morpho's render of the tinted glass with Specular Tint 0 is outside the tolerance of
    Cycles' tinted picture (measured: 23-24 of 48 blocks, up to 130 % off; with the tint but
    without the per-microfacet Fresnel blend, 8-10 blocks up to 27 % off)."""
    out, results = parity
    cycles, _ = parity_checks.load_pair(out, results, case)
    untinted = np.load(out / f"{case}_off_morpho.npy")
    assert len(parity_checks.compare_blocks(cycles, untinted, BLOCKS, RADIANCE_TOLERANCE).failures) >= 8


@pytest.mark.parametrize("case", TEXTURED_SCENE_CASES)
def test_textured_scene_from_files_matches_cycles_at_p90(parity, case):
    """An Image Texture from a PNG (through OIIO) and a tangent-space Normal Map from a PNG, lit
    by a sun: 90 % of the blocks within 3 % of Cycles (issue 11's floor for whole scenes)."""
    out, results = parity
    cycles, morpho = parity_checks.load_pair(out, results, case)
    p90 = parity_checks.block_p90(cycles, morpho, BLOCKS)
    print(f"{case}: block p90 error {p90:.2%}")
    if not p90 <= TEXTURED_P90_TOLERANCE:
        image = parity_checks.write_comparison(out, case, cycles, morpho)
        pytest.fail(f"{case}: block p90 error {p90:.2%} > {TEXTURED_P90_TOLERANCE:.0%}; see {image}")
    assert cycles[..., :3].std() > 0.02, "the scene shows no texture"


@pytest.mark.parametrize("case", SILHOUETTE_CASES)
def test_silhouettes_match_cycles(parity, case):
    out, results = parity
    cycles, morpho = parity_checks.load_pair(out, results, case)
    iou = parity_checks.mask_iou(cycles[..., 3], morpho[..., 3])
    if iou < IOU_FLOOR:
        image = parity_checks.write_comparison(out, case, cycles, morpho, channel=3)
        pytest.fail(f"{case}: mask IoU {iou:.4f} < {IOU_FLOOR}; see {image}")
    assert (cycles[..., 3] > 0.5).sum() > 1000, "the objects barely show: the case tests nothing"


def test_the_checks_catch_a_one_pixel_shift_and_a_3_percent_error(parity):
    """The floors are tight enough to see the errors they guard against."""
    out, results = parity
    cycles, _ = parity_checks.load_pair(out, results, "persp_auto_wide")
    shifted = np.roll(cycles, 1, axis=1)
    assert parity_checks.mask_iou(cycles[..., 3], shifted[..., 3]) < IOU_FLOOR
    lit, _ = parity_checks.load_pair(out, results, "sun")
    brighter = lit * np.float32(1.03)
    assert parity_checks.compare_blocks(lit, brighter, BLOCKS, RADIANCE_TOLERANCE).failures
    assert not parity_checks.compare_blocks(lit, lit, BLOCKS, RADIANCE_TOLERANCE).failures
    path = parity_checks.write_comparison(out, "selftest", lit, brighter)
    assert path.stat().st_size > 0
