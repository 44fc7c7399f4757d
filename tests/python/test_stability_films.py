"""Thin films where fixed sampling fails: thick films (0.1-10 um), oblique to grazing incidence
(to 89.9 deg), absorbing layers, total internal reflection (a film seen from inside glass).

Renders of a smooth film under a uniform D65 world (one colour per image) against the
double-precision solver on a 0.02 nm grid (bench/stability_chart.py); numbers in
docs/STABILITY.md.
"""
import pathlib
import sys

import numpy as np
import pytest

import morpho_core

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[2] / "bench"))
import stability_chart as sc  # noqa: E402
from metrics import lab_from_linear_srgb  # noqa: E402
from todays_bounds import assert_no_worse_than  # noqa: E402

THICK = [(1.5, 5000.0)]


def film_error(layers, config, angle_deg=0.0, substrate=1.0, ambient=1.0):
    result = sc.render_film(layers, config, angle_deg, substrate, ambient)
    return sc.pixel_delta_e(result, sc.film_reference_rgb(layers, angle_deg, substrate, ambient)), result


def chroma(rgb):
    lab = lab_from_linear_srgb(np.asarray(rgb, float))
    return float(np.hypot(lab[1], lab[2]))


@pytest.mark.parametrize("thickness_nm", [300.0, 3000.0, 10000.0])
@pytest.mark.parametrize("angle_deg", [0.0, 60.0])
def test_one_nanometre_bins_reproduce_the_fine_reference(thickness_nm, angle_deg):
    layers = [(1.5, thickness_nm)]
    result = sc.film_scene(layers, angle_deg=angle_deg).render({"samples": 1, "max_depth": 2, "spectral": {"samples": 400}})
    assert sc.pixel_delta_e(result, sc.film_reference_rgb(layers, angle_deg)) < 0.1


# Today's CIEDE2000 misses of the three-wavelength shortcut (deterministic renders).
RGB_SHORTCUT_TODAY = {300.0: 10.22, 1000.0: 21.62, 3000.0: 20.36, 5000.0: 10.31, 10000.0: 24.67}


@pytest.mark.parametrize("thickness_nm", list(RGB_SHORTCUT_TODAY))
def test_three_wavelength_rgb_misses_film_colours_by_no_more_than_today(thickness_nm):
    error, _ = film_error([(1.5, thickness_nm)], "rgb (3 wavelengths)")
    assert_no_worse_than(error, RGB_SHORTCUT_TODAY[thickness_nm], f"rgb mode, {thickness_nm:g} nm film")


@pytest.mark.xfail(strict=False, reason="three wavelengths cannot resolve a film's fringes: 10-25 dE "
                                        "today (docs/STABILITY.md); hybrid and auto exist for this")
@pytest.mark.parametrize("thickness_nm", [300.0, 5000.0])
def test_three_wavelength_rgb_reproduces_film_colours(thickness_nm):
    assert film_error([(1.5, thickness_nm)], "rgb (3 wavelengths)")[0] <= sc.AUTO_TOLERANCE


def test_coarse_bins_alias_a_5_um_film_no_worse_than_today():
    # The fringes are ~20 nm apart: their average is nearly grey; 16 bin centres pick a colour
    # (chroma 32 today, error 19.2 dE).
    reference = sc.film_reference_rgb(THICK)
    error, _ = film_error(THICK, "sampled 16")
    assert chroma(reference) < 2.0
    assert_no_worse_than(error, 19.19, "sampled 16 on a 5 um film")


def test_bin_averaged_films_alias_no_worse_than_today():
    assert_no_worse_than(film_error(THICK, "sampled 16, films x4")[0], 2.35, "films x4 at 5 um")
    assert_no_worse_than(film_error([(1.5, 10000.0)], "sampled 16, films x4")[0], 8.85, "films x4 at 10 um")


@pytest.mark.xfail(strict=False, reason="four film samples per 25 nm bin still alias a 10 um film's "
                                        "~8 nm fringes: 8.9 dE today")
def test_bin_averaged_films_remove_aliasing_at_10_um():
    assert film_error([(1.5, 10000.0)], "sampled 16, films x4")[0] <= sc.AUTO_TOLERANCE


@pytest.mark.parametrize("thickness_nm", [300.0, 5000.0])
def test_rgb_integrated_integrates_films_on_the_spectral_grid(thickness_nm):
    # rgb_integrated evaluates films at the centres of the spectral.samples bins, so at the default
    # 16 bins it aliases like sampled 16; film_samples_per_bin box-filters each bin as sampled does.
    layers = [(1.5, thickness_nm)]
    integrated = sc.render_film(layers, "rgb_integrated")["combined"]
    np.testing.assert_allclose(integrated, sc.render_film(layers, "sampled 16")["combined"], rtol=1e-4, atol=1e-6)
    averaged = sc.film_scene(layers).render({"samples": 1, "mode": "rgb_integrated", "spectral": {"film_samples_per_bin": 4}})
    sampled_averaged = sc.film_scene(layers).render({"samples": 1, "spectral": {"film_samples_per_bin": 4}})
    assert not np.array_equal(averaged["combined"], integrated)
    np.testing.assert_allclose(averaged["combined"], sampled_averaged["combined"], rtol=1e-4, atol=1e-6)


def test_auto_picks_more_bins_for_thicker_films_and_meets_its_tolerance():
    bins = []
    for thickness_nm in (100.0, 300.0, 1000.0, 2000.0, 3000.0, 5000.0, 10000.0):
        error, result = film_error([(1.5, thickness_nm)], "auto")
        assert error <= sc.AUTO_TOLERANCE + 0.05, (thickness_nm, sc.auto_choice(result), error)
        bins.append(sc.chosen_bins(result))
    # Not strictly monotonic: auto checks films down to grazing incidence, where a 1 um film's
    # saturated fringes cost more bins than a 2 um film's washed-out ones, and the thickest films are
    # cheaper bin-averaged (16 ... 96 bins measured).
    assert max(bins) >= 4 * bins[0] and bins[-1] > bins[0], bins


def test_auto_misses_a_5_um_film_at_89_degrees_by_no_more_than_today():
    assert_no_worse_than(film_error([(1.5, 5000.0)], "auto", 89.0)[0], 0.71, "auto, 5 um at 89 deg")


@pytest.mark.parametrize("thickness_nm, angle_deg", [(1000.0, 45.0), (1000.0, 60.0), (3000.0, 60.0), (5000.0, 60.0)])
def test_auto_meets_its_tolerance_at_the_angles_it_checks(thickness_nm, angle_deg):
    error, result = film_error([(1.5, thickness_nm)], "auto", angle_deg)
    assert error <= sc.AUTO_TOLERANCE + 0.05, (sc.auto_choice(result), error)


@pytest.mark.parametrize("layers, angle_deg, substrate, ambient", [
    ([(1.5, 1000.0)], 75.0, 1.0, 1.0),
    ([(1.5, 1000.0)], 85.0, 1.0, 1.0),
    ([(1.5, 5000.0)], 85.0, 1.0, 1.0),
    pytest.param([(1.5, 5000.0)], 89.0, 1.0, 1.0, marks=pytest.mark.xfail(strict=False, reason=(
        "auto checks films at cos(theta) down to 0.02 (88.9 deg); a 5 um film at 89 deg still "
        "exceeds the tolerance: 0.71 dE today (docs/STABILITY.md, open problems; bounded below)"))),
    ([(1.5, 5000.0)], 89.9, 1.0, 1.0),
    ([("Au", 40.0)], 45.0, 1.0, 1.5),
])
def test_auto_meets_its_tolerance_at_oblique_and_grazing_incidence(layers, angle_deg, substrate, ambient):
    error, result = film_error(layers, "auto", angle_deg, substrate, ambient)
    assert error <= sc.AUTO_TOLERANCE + 0.05, (sc.auto_choice(result), error)


STACKS = {  # layers, substrate, lossless (R + T = 1)
    "thick dielectric": ([(1.5, 10000.0)], 1.0, True),
    "gold on copper": ([("Au", 500.0)], "Cu", False),
    "thick gold": ([("Au", 10000.0)], "Cu", False),
    "quarter-wave": (morpho_core.thin_film_preset("tio2_sio2_quarter_wave")["layers"], "SiO2", False),  # TiO2 absorbs < 400 nm
    "weak absorber": ([(1.5 + 0.01j, 5000.0)], 1.0, False),
    "strong absorber": ([(2.0 + 10.0j, 10000.0), (1.4, 3000.0)], 1.0, False),
}
ANGLES_DEG = [0.0, 45.0, 80.0, 85.0, 89.0, 89.9, 89.99, 90.0]


@pytest.mark.parametrize("stack", list(STACKS))
def test_solver_stays_in_bounds_to_grazing_incidence(stack):
    layers, substrate, lossless = STACKS[stack]
    wl = np.arange(380.0, 781.0, 2.0)
    previous = None
    for angle in ANGLES_DEG:
        r = morpho_core.thin_film_reflectance(wl, np.radians(angle), layers, substrate)
        t = morpho_core.thin_film_transmittance(wl, np.radians(angle), layers, substrate)
        assert np.all(np.isfinite(r)) and np.all(np.isfinite(t)), angle
        assert r.min() >= 0.0 and t.min() >= 0.0 and np.max(r + t) <= 1.0 + 1e-12, angle
        if lossless:
            np.testing.assert_allclose(r + t, 1.0, atol=1e-12)
        # Toward 90 deg every stack becomes a mirror; above the pseudo-Brewster angle of a metal
        # (~85 deg for n = 2 + 10i, where R_p dips) 1 - R falls monotonically.
        if angle >= 89.0 and previous is not None:
            assert np.mean(1.0 - r) < previous, angle
        previous = np.mean(1.0 - r)
    np.testing.assert_allclose(r, 1.0, atol=1e-12)  # 90 deg


@pytest.mark.parametrize("stack", list(STACKS))
def test_render_path_float_solver_stays_in_bounds(stack):
    layers, substrate, _ = STACKS[stack]
    wl = np.arange(380.0, 781.0, 0.5)
    prepared = morpho_core.PreparedThinFilm(wl, layers, substrate)
    for angle in ANGLES_DEG:
        r = np.asarray(prepared.reflectance(np.cos(np.radians(angle))))
        assert np.all(np.isfinite(r)) and r.min() >= 0.0 and r.max() <= 1.0, (angle, r.min(), r.max())
        double = morpho_core.thin_film_reflectance(wl, np.radians(angle), layers, substrate)
        assert np.abs(r - double).max() < 2e-3, angle  # float phase of 10 um layers: ~5e-4 measured


@pytest.mark.parametrize("config", ["sampled 16", "auto", "rgb (3 wavelengths)", "rgb_integrated", "composite 16"])
@pytest.mark.parametrize("thickness_nm", [300.0, 5000.0, 10000.0])
def test_grazing_renders_stay_in_bounds_and_near_a_mirror(config, thickness_nm):
    error, result = film_error([(1.5, thickness_nm)], config, 89.9)
    if result["spectrum"] is not None:
        bounds = sc.pass_bounds(result)
        assert bounds["finite"] and bounds["min_spectrum"] >= 0.0 and bounds["dropped"] == 0
    assert np.all(np.isfinite(result["combined"]))
    assert error < 2.5, error  # the film is a mirror with dips ~0.1 nm wide: 1.9 dE at most measured


def test_absorption_removes_the_fringes_that_alias():
    errors = [film_error([(complex(1.5, k), 5000.0)], "sampled 16")[0] for k in (0.0, 0.01, 0.05)]
    assert errors[2] < 0.5, errors  # a strong absorber has no fringes left to alias: 0.18 measured
    assert_no_worse_than(errors[0], 19.19, "k = 0")
    assert_no_worse_than(errors[1], 9.25, "k = 0.01")


def test_a_thick_metal_layer_renders_as_the_bulk_metal():
    thick = sc.film_scene([("Au", 10000.0)], "Cu").render({"samples": 1})["combined"]
    bulk = sc.film_scene([], "Au").render({"samples": 1})["combined"]
    np.testing.assert_allclose(thick, bulk, atol=1e-6)


CRITICAL_DEG = np.degrees(np.arcsin(1.0 / 1.5))


@pytest.mark.parametrize("layers", [[], [(1.33, 5000.0)], [(2.0, 300.0)], [(1.0, 2000.0), (1.7, 150.0)]])
def test_total_internal_reflection_from_inside_glass_is_exact(layers):
    wl = np.arange(380.0, 781.0, 1.0)
    for angle in np.arange(CRITICAL_DEG - 1.0, 90.0, 0.25):
        r = morpho_core.thin_film_reflectance(wl, np.radians(angle), layers, 1.0, ambient=1.5)
        t = morpho_core.thin_film_transmittance(wl, np.radians(angle), layers, 1.0, ambient=1.5)
        # Double rounding through a 2 um evanescent gap reaches R = 1 + 5e-12.
        assert np.all(np.isfinite(r)) and r.min() >= 0.0 and r.max() <= 1.0 + 1e-10, angle
        np.testing.assert_allclose(r + t, 1.0, atol=1e-10)
        if angle > CRITICAL_DEG + 1e-9:
            np.testing.assert_allclose(r, 1.0, atol=1e-12)


def test_frustrated_total_internal_reflection_falls_with_the_gap():
    # Glass | air gap d | glass beyond the critical angle: transmission by tunnelling, ~e^{-2 kappa d}.
    wl = np.array([550.0])
    t = [float(morpho_core.thin_film_transmittance(wl, np.radians(50.0), [(1.0, d)], 1.5, ambient=1.5)[0]) for d in (50.0, 200.0, 800.0)]
    assert 1.0 > t[0] > t[1] > t[2] > 0.0 and t[2] < 1e-3, t


@pytest.mark.parametrize("config", ["sampled 16", "auto", "rgb (3 wavelengths)"])
@pytest.mark.parametrize("angle_deg", [45.0, 89.9])
def test_total_internal_reflection_renders_as_a_white_mirror(config, angle_deg):
    layers = [(1.33, 5000.0)]
    error, result = film_error(layers, config, angle_deg, 1.0, 1.5)
    assert error < 0.3, error  # sampled 16 keeps its D65 white-point error, 0.2 dE
    assert np.all(np.isfinite(result["combined"]))
