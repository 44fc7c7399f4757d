"""CIEDE2000 against the test pairs published by Sharma, Wu and Dalal (2005), Table 1."""
import pathlib
import sys

import numpy as np
import pytest

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[2] / "bench"))
from metrics import delta_e2000, image_delta_e, lab_from_linear_srgb, lab_from_xyz, reference_white  # noqa: E402

# (L1, a1, b1, L2, a2, b2, dE00): pairs 1, 2, 7, 13, 17, 19, 25, 30, 34 of Table 1.
SHARMA_PAIRS = [
    (50.0000, 2.6772, -79.7751, 50.0000, 0.0000, -82.7485, 2.0425),
    (50.0000, 3.1571, -77.2803, 50.0000, 0.0000, -82.7485, 2.8615),
    (50.0000, 0.0000, 0.0000, 50.0000, -1.0000, 2.0000, 2.3669),
    (50.0000, 2.4900, -0.0010, 50.0000, -2.4900, 0.0011, 7.2195),
    (50.0000, 2.5000, 0.0000, 73.0000, 25.0000, -18.0000, 27.1492),
    (50.0000, 2.5000, 0.0000, 50.0000, 3.1736, 0.5854, 1.0000),
    (60.2574, -34.0099, 36.2677, 60.4626, -34.1751, 39.4387, 1.2644),
    (35.0831, -44.1164, 3.7933, 35.0232, -40.0716, 1.5901, 1.8645),
    (22.7233, 20.0904, -46.6940, 23.0331, 14.9730, -42.5619, 2.0373),
]


@pytest.mark.parametrize("pair", SHARMA_PAIRS)
def test_ciede2000_matches_sharma_test_data(pair):
    lab1, lab2, expected = np.array(pair[:3]), np.array(pair[3:6]), pair[6]
    assert delta_e2000(lab1, lab2) == pytest.approx(expected, abs=1e-4)
    assert delta_e2000(lab2, lab1) == pytest.approx(expected, abs=1e-4)  # symmetric


def test_lab_of_the_white_point_and_of_srgb_white():
    np.testing.assert_allclose(lab_from_xyz([0.95047, 1.0, 1.08883]), [100, 0, 0], atol=1e-9)
    np.testing.assert_allclose(lab_from_linear_srgb([1.0, 1.0, 1.0]), [100, 0, 0], atol=2e-4)
    assert delta_e2000(lab_from_xyz([0.2, 0.3, 0.4]), lab_from_xyz([0.2, 0.3, 0.4])) == 0.0


def test_region_images_compare_with_the_whole_frames_white():
    """bench/accuracy.py's bias check renders only a region: its errors over the region's pixels,
    Lab relative to the whole frame's white, are those of the whole frames (the black outside the
    region would move the 99.5th-percentile white)."""
    rng = np.random.default_rng(3)
    reference = rng.uniform(0.0, 2.0, (32, 32, 4))
    reference[:4, :4] = 40.0  # the sun, outside the region: it sets the whole frame's white
    test = reference * rng.uniform(0.9, 1.1, (32, 32, 4))
    mask = np.zeros((32, 32), bool)
    mask[10:14, 5:20] = True
    whole = image_delta_e(test, reference, mask=mask)
    region_ref, region_test = np.zeros_like(reference), np.zeros_like(test)
    region_ref[8:16, 4:22], region_test[8:16, 4:22] = reference[8:16, 4:22], test[8:16, 4:22]
    white = reference_white(reference)
    assert image_delta_e(region_test, region_ref, mask=mask, white=white) == pytest.approx(whole)
    assert abs(image_delta_e(region_test, region_ref, mask=mask)["mean"] - whole["mean"]) > 0.2 * whole["mean"]
