"""Saturated and out-of-gamut RGB through RGB -> spectrum (Jakob-Hanika and Sun, reflectance and
illuminant): round-trip error, bounds, and what happens outside the gamut (documented: a
reflectance's RGB is clamped per component to [0, 1], an illuminant's to >= 0; non-finite RGB is
an error), in the core's functions and in renders.
"""
import pathlib
import sys

import numpy as np
import pytest

import morpho_core
from render_scenes import quad_arrays, top_down_camera

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[2] / "bench"))
import stability_chart as sc  # noqa: E402
from todays_bounds import assert_no_worse_than  # noqa: E402

METHODS = ["jakob_hanika", "sun"]
KINDS = ["reflectance", "illuminant"]
PRIMARIES = list(sc.SATURATED.values())
OUT_OF_GAMUT = [(2, 0, 0), (0, 0, 1.5), (1.5, 1.5, 1.5), (10, 0, 0), (1e6, 0, 0), (30, 30, 30), (1.5, 1.0, 0.5),
                (-0.2, 0.5, 0.5), (0.5, -1, 0.5), (1e-8, 0, 0), (0, 0, 0)]
WL = np.arange(360.0, 831.0)


@pytest.mark.parametrize("kind", KINDS)
@pytest.mark.parametrize("rgb", PRIMARIES)
def test_jakob_hanika_reproduces_saturated_colours_exactly(rgb, kind):
    _, back, target = sc.upsampling_round_trip(rgb, "jakob_hanika", kind)
    np.testing.assert_allclose(back, target, atol=1e-5)


# Sun's method today: three Gaussians under the bound cannot make the primaries (largest
# component error, CIEDE2000), the same for reflectances and illuminants.
SUN_MISSES_TODAY = {(1, 0, 0): (0.073, 5.64), (0, 0, 1): (0.058, 9.21), (0, 1, 0): (0.058, 2.12)}


@pytest.mark.parametrize("kind", KINDS)
@pytest.mark.parametrize("rgb", list(SUN_MISSES_TODAY))
def test_sun_misses_bright_saturated_colours_by_no_more_than_today(rgb, kind):
    _, back, target = sc.upsampling_round_trip(rgb, "sun", kind)
    largest, delta_e = float(np.abs(back - target).max()), sc.rgb_delta_e(back, target)
    assert_no_worse_than(largest, SUN_MISSES_TODAY[rgb][0], f"Sun's method, largest error for {rgb}", absolute=0.002)
    assert_no_worse_than(delta_e, SUN_MISSES_TODAY[rgb][1], f"Sun's method, dE for {rgb}")
    if delta_e > 0.5:   # a miss is reported as the energy the bound clamped away
        assert morpho_core.sun_clamped_energy(np.array(rgb, float), kind) > 0.0


@pytest.mark.xfail(strict=False, reason="Sun's three bounded Gaussians miss the primaries by 2-9 dE today")
@pytest.mark.parametrize("kind", KINDS)
def test_sun_reproduces_bright_saturated_colours(kind):
    for rgb in SUN_MISSES_TODAY:
        _, back, target = sc.upsampling_round_trip(rgb, "sun", kind)
        assert sc.rgb_delta_e(back, target) < 1.0, rgb


@pytest.mark.parametrize("kind", KINDS)
@pytest.mark.parametrize("method", METHODS)
def test_spectra_stay_in_bounds_for_any_input(method, kind):
    for rgb in PRIMARIES + OUT_OF_GAMUT:
        s, _, _ = sc.upsampling_round_trip(rgb, method, kind)
        assert np.all(np.isfinite(s)) and s.min() >= 0.0, rgb
        if kind == "reflectance":
            assert s.max() <= 1.0, rgb


@pytest.mark.parametrize("method", METHODS)
def test_reflectances_clamp_each_component_to_the_unit_range(method):
    def up(rgb):
        return morpho_core.spectrum_from_linear_srgb(np.array(rgb, float), WL, method, "reflectance")
    for rgb in OUT_OF_GAMUT:
        np.testing.assert_array_equal(up(rgb), up(np.clip(rgb, 0.0, 1.0)), err_msg=str(rgb))
    # Per-component clamping changes the hue of an over-range colour: (1.5, 1, 0.5) becomes
    # (1, 1, 0.5), not the same hue at full brightness (1, 2/3, 1/3).
    _, back, _ = sc.upsampling_round_trip((1.5, 1.0, 0.5), method, "reflectance")
    assert sc.rgb_delta_e(back, np.array([1.0, 2.0 / 3.0, 1.0 / 3.0])) > 10.0


@pytest.mark.parametrize("method", METHODS)
def test_illuminants_drop_negative_components_and_scale_linearly(method):
    def up(rgb):
        return morpho_core.spectrum_from_linear_srgb(np.array(rgb, float), WL, method, "illuminant")
    np.testing.assert_array_equal(up((-0.2, 0.5, 0.5)), up((0.0, 0.5, 0.5)))
    for rgb in ((1, 0, 0), (0, 0, 1), (1, 1, 1), (0.2, 0.7, 0.1)):
        for scale in (10.0, 1e6):  # light strengths far above 1 keep their shape
            expected = scale * up(rgb)
            assert np.abs(up(np.array(rgb) * scale) - expected).max() < 1e-6 * expected.max(), (rgb, scale)


@pytest.mark.parametrize("kind", KINDS)
@pytest.mark.parametrize("method", METHODS)
def test_non_finite_rgb_is_an_error(method, kind):
    for bad in ((np.nan, 0, 0), (0, np.inf, 0)):
        with pytest.raises(ValueError, match="non-finite"):
            morpho_core.spectrum_from_linear_srgb(np.array(bad, float), WL, method, kind)


def plane(elements, light_color=(1.0, 1.0, 1.0), strength=np.pi):
    """A plane under an overhead RGB sun of strength pi: a diffuse albedo a shows as a."""
    scene = morpho_core.Scene()
    vertices, triangles = quad_arrays(10.0)
    material = scene.add_material({"name": "m", "elements": elements})
    scene.add_instance(scene.add_mesh("plane", vertices, triangles), np.eye(4), [material])
    scene.add_light({"type": "SUN", "matrix": np.eye(4), "strength": strength, "color": list(light_color)})
    scene.set_world({"color": [0, 0, 0], "strength": 0.0})
    scene.set_camera(top_down_camera(size=2))
    return scene


WHITE = [{"type": "spectral_diffuse", "reflectance": {"kind": "constant", "value": 1.0}}]


@pytest.mark.parametrize("upsampling", METHODS)
def test_a_bright_saturated_rgb_light_on_a_spectral_element_stays_in_bounds(upsampling):
    # The RGB light is upsampled as an illuminant for the spectral element; colour (10, 0, 0) and
    # strength x 10 are the same light.
    by_colour = plane(WHITE, (10.0, 0.0, 0.0)).render({"samples": 1, "upsampling": upsampling})
    by_strength = plane(WHITE, (1.0, 0.0, 0.0), 10 * np.pi).render({"samples": 1, "upsampling": upsampling})
    np.testing.assert_allclose(by_colour["combined"], by_strength["combined"], rtol=1e-5, atol=1e-6)
    bounds = sc.pass_bounds(by_colour)
    assert bounds["finite"] and bounds["min_xyz"] >= 0.0 and bounds["min_spectrum"] >= 0.0 and bounds["dropped"] == 0
    red = by_colour["combined"][0, 0, :3]
    # Jakob-Hanika is exact up to the 16-bin sampling (1.5 %); Sun's Gaussians lose 7.5 % of red.
    tolerance = 0.02 if upsampling == "jakob_hanika" else 0.1
    assert abs(red[0] - 10.0) < 10.0 * tolerance, red


@pytest.mark.parametrize("color", [[1.5, 0.2, 0.2], [0.2, 0.2, 1.0001]])
def test_an_over_unit_albedo_is_rejected_like_an_over_unit_spectral_reflectance(color):
    # An RGB reflectance above 1 is rejected as a spectral one is (docs/STABILITY.md, open
    # problem 4): every mode then renders the same material. The add-on clamps Blender's colours.
    with pytest.raises(ValueError, match="'color' components must be within 0 to 1"):
        plane([{"type": "diffuse", "color": color}])
    with pytest.raises(ValueError, match="reflectance above 1"):
        plane([{"type": "diffuse", "spectrum": {"kind": "constant", "value": max(color)}}])


def test_negative_colours_are_rejected_by_the_scene():
    with pytest.raises(ValueError, match="negative"):
        plane([{"type": "diffuse", "color": [-0.2, 0.5, 0.5]}])
    with pytest.raises(ValueError, match="negative"):
        plane(WHITE, (-1.0, 1.0, 1.0))
