"""Camera and time against Cycles, rendered by the same Blender from the same scenes
(scripts/camera_parity_cases.py; Cycles CPU, bounces 0, no denoiser, box filter; Morpho's path
integrator at max bounces 0; both engines at 256 samples, transparent film):

- depth of field: a bokeh of small bright emissive spheres in front of and behind a lit sphere
  (they also light it, in both engines), with a round aperture, a 5-blade rotated anamorphic
  one, a focus object, an orthographic lens (and the same scene through a pinhole, as a control);
- motion blur: a rotating bar (5 motion keys), a translating sphere (shutter starting on the
  frame, ramped shutter curve), a deforming sphere (animated Simple Deform), a camera pan, and
  the shadow of a sphere flying by out of view (its blur comes from the shadow rays' time: with
  them traced at the middle of the shutter Morpho's p90 error measured 38 %);
- panoramic cameras: equirectangular (full and a latitude/longitude range), fisheye
  equidistant, equisolid and lens polynomial, mirror ball.

Floors (issue 14): the 90th percentile of the per-block relative errors (8 x 8 blocks, per
channel) is at most 3 %, and the silhouettes (alpha > 0.5) agree with IoU >= 0.99.

The tolerance is statistical: both renders are noisy. Measured on this machine (2026-12-17)
with two seeds per engine (MORPHO_PARITY_SEED=0/1 scripts/camera_parity_cases.py), with the path
integrator: the noise alone (same engine, other seed) gives p90 <= 1.11 % and IoU >= 0.993 in
every case; Morpho against Cycles gives p90 0.09-1.60 % (worst dof_ortho) and IoU 0.992-1.000
(worst dof_focus_object, whose defocused subject has a long soft rim: its seed-to-seed IoU is
0.993-0.995). With the Whitted tracer (before the path integrator, specks not lighting the
subject in Cycles) it was p90 0.09-1.48 %, IoU 0.992-1.000, noise p90 <= 1.0 %. Before the path
integrator's shadow rays stopped short of a sampled point on an emitter (commit aeb0601) the
specks lit the subject with 2/3 of Cycles' light, and the depth of field cases measured p90
1.6-2.3 %. So the 3 % floor sits 2x above the measured error, the 0.99 IoU floor just below
the noise of the blurred silhouettes, and the checks below make sure each case has something to
get wrong (a missing object motion measured p90 4.6-5.4 %, IoU 0.967-0.988; a pinhole for a lens
3.9-28 %; a shadow ray at the middle of the shutter 38 %). motion_shadow: p90 0.60-0.61 %
against Cycles, 0.55-0.68 % seed to seed.

A failing case writes <case>_compare.png (Cycles | Morpho | 4 x |difference|) next to the
renders, whose folder the assertion names.
"""
import numpy as np
import pytest

import harness
import parity_checks

CASES = ["dof_round", "dof_blades5", "dof_focus_object", "dof_pinhole", "dof_ortho",
         "motion_rotate", "motion_translate", "motion_deform", "motion_camera_pan", "motion_shadow",
         "pano_equirectangular", "pano_equirectangular_range", "pano_fisheye_equidistant",
         "pano_fisheye_equisolid", "pano_fisheye_polynomial", "pano_mirrorball"]
# Cases whose silhouettes are blurred (motion_shadow's floor fills the frame).
BLURRED = [c for c in CASES if c.startswith(("dof_", "motion_")) and c not in ("dof_pinhole", "motion_shadow")]
BLOCKS = (8, 8)
P90_FLOOR = 0.03
IOU_FLOOR = 0.99


@pytest.fixture(scope="module")
def parity(tmp_path_factory):
    out = tmp_path_factory.mktemp("camera_parity")
    results, _ = harness.run_script("camera_parity_cases.py", out)
    return out, results


@pytest.mark.parametrize("case", CASES)
def test_camera_and_time_match_cycles(parity, case):
    out, results = parity
    cycles, morpho = parity_checks.load_pair(out, results, case)
    p90 = parity_checks.block_p90(cycles, morpho, BLOCKS)
    iou = parity_checks.mask_iou(cycles[..., 3], morpho[..., 3])
    if p90 > P90_FLOOR or iou < IOU_FLOOR:
        image = parity_checks.write_comparison(out, case, cycles, morpho)
        pytest.fail(f"{case}: per-block p90 error {p90:.2%} (floor {P90_FLOOR:.0%}), silhouette IoU "
                    f"{iou:.4f} (floor {IOU_FLOOR}); see {image}")
    assert (cycles[..., 3] > 0.5).sum() > 300, "the objects barely show: the case tests nothing"


@pytest.mark.parametrize("case", BLURRED)
def test_each_blurred_case_is_blurred(parity, case):
    """Partly covered pixels (0.05 < alpha < 0.95) are a real share of the silhouette in the
    Cycles reference, so a Morpho render without the blur fails the comparison."""
    out, results = parity
    cycles, _ = parity_checks.load_pair(out, results, case)
    alpha = cycles[..., 3]
    partial = np.count_nonzero((alpha > 0.05) & (alpha < 0.95))
    assert partial > 0.15 * np.count_nonzero(alpha > 0.5), f"{case}: {partial} partly covered pixels"


def test_the_comparison_sees_a_missing_blur(parity):
    """The pinhole render of the bokeh scene against the depth of field one, and the unblurred
    and blurred silhouettes of one scene, fail the floors: the checks can fail."""
    out, results = parity
    _, pinhole = parity_checks.load_pair(out, results, "dof_pinhole")
    cycles, _ = parity_checks.load_pair(out, results, "dof_round")
    assert parity_checks.block_p90(cycles, pinhole, BLOCKS) > P90_FLOOR
    moving, _ = parity_checks.load_pair(out, results, "motion_translate")
    shifted = np.roll(moving, 2, axis=1)  # a blur two pixels off
    assert parity_checks.mask_iou(moving[..., 3], shifted[..., 3]) < IOU_FLOOR


def test_the_flying_sphere_casts_a_partial_shadow(parity):
    """Under a sun and a black world a frozen sphere's shadow is black; moving 1.7 diameters over
    the shutter, no block of the floor is in shadow for the whole shutter (Cycles' picture: the
    darkest block measured 0.66 of the brightest)."""
    out, results = parity
    cycles, _ = parity_checks.load_pair(out, results, "motion_shadow")
    means = parity_checks.block_means(cycles, BLOCKS).mean(axis=2)
    assert 0.3 < means.min() / means.max() < 0.9, means.round(3)


def test_fisheye_outside_the_lens_is_black_and_opaque_in_both(parity):
    """Cycles adds no light where a fisheye sees nothing and leaves the pixel opaque."""
    out, results = parity
    cycles, morpho = parity_checks.load_pair(out, results, "pano_fisheye_equidistant")
    for image in (cycles, morpho):
        assert np.all(image[0, 0, :3] == 0.0) and image[0, 0, 3] == pytest.approx(1.0)
