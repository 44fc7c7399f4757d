"""Spiky lights (CIE F2, F11, an RGB LED, a 532 nm laser) under each spectral representation:
which representation fails, how far, and that what Morpho picks stays within its tolerance.

Errors are CIEDE2000 of light x reflectance (38 measured colours: ColorChecker 24 + CIE TCS 14)
against the 1 nm product, in the representation's own arithmetic (numbers in docs/STABILITY.md,
chart in docs/stability.png) and in rendered pixels of a ColorChecker plane.
"""
import pathlib
import sys

import numpy as np
import pytest

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[2] / "bench"))
import stability_chart as sc  # noqa: E402
from todays_bounds import assert_no_worse_than  # noqa: E402

LIGHTS = sc.spiky_lights()
COLOURS = sc.reflectances()


def mean_delta_e(light, representation, size):
    return float(sc.light_reflectance_delta_e(LIGHTS[light], COLOURS, representation, size).mean())


def render_checker(light, spectral, samples=1, **settings):
    return sc.checker_scene(LIGHTS[light]).render({"samples": samples, "spectral": spectral, **settings})


@pytest.mark.parametrize("light", list(LIGHTS))
def test_one_nanometre_render_reproduces_the_reference_product(light):
    # Calibrates the render comparisons: 400 bins of 1 nm (centres at x.5 nm) against 1 nm sums.
    de = sc.checker_delta_e(render_checker(light, {"samples": 400}), LIGHTS[light])
    assert de.max() < 0.2, de.max()


@pytest.mark.parametrize("light", list(LIGHTS))
@pytest.mark.parametrize("spectral, representation, size", [
    ({"samples": 16}, "sampled", 16),
    ({"representation": "composite", "fourier_terms": 16}, "composite", 16),
    ({"representation": "composite", "fourier_terms": 8, "max_spikes": 0}, "fourier", 8),
])
def test_renders_compute_what_the_representation_defines(light, spectral, representation, size):
    # The renderer's pixels equal the representation's arithmetic (bin averages x centre values,
    # or Sun's truncated product), so the numeric sweeps below describe renders.
    rendered = sc.checker_delta_e(render_checker(light, spectral), LIGHTS[light])
    predicted = sc.light_reflectance_delta_e(LIGHTS[light], sc.reflectances(sc.CHECKER), representation, size)
    np.testing.assert_allclose(rendered, predicted, atol=0.03)


def test_sampled_converges_under_daylight():
    errors = [mean_delta_e("D65", "sampled", n) for n in (4, 8, 16, 32, 64)]
    assert all(a > b for a, b in zip(errors, errors[1:])), errors
    assert errors[2] < 0.5  # the default 16 bins


@pytest.mark.parametrize("light", ["F2", "F11", "LED"])
def test_sampled_16_fails_under_line_spectra_and_needs_about_32_bins(light):
    at_16 = mean_delta_e(light, "sampled", 16)
    assert at_16 > 3 * mean_delta_e("D65", "sampled", 16)  # F2 0.96, F11 1.69, LED 2.64 vs D65 0.29
    assert float(sc.light_reflectance_delta_e(LIGHTS[light], COLOURS, "sampled", 16).max()) > 2.0
    assert mean_delta_e(light, "sampled", 12) > 2.0
    assert mean_delta_e(light, "sampled", 48) < sc.AUTO_TOLERANCE


def test_sampled_aliases_a_coarse_grid_non_monotonically():
    # Under the LED, 6 bins are worse than 4: the bands fall between centres differently.
    assert mean_delta_e("LED", "sampled", 6) > 1.5 * mean_delta_e("LED", "sampled", 4)


def test_no_sampled_grid_up_to_81_bins_resolves_a_laser_line():
    # One bin averages the line's power and its CMF weight over the bin's width: a hue shift.
    for n in sc.SAMPLED_SIZES:
        assert mean_delta_e("laser 532", "sampled", n) > 5.0, n


@pytest.mark.parametrize("m", sc.COMPOSITE_SIZES)
def test_composite_with_its_spike_is_exact_for_a_laser(m):
    assert mean_delta_e("laser 532", "composite", m) < 1e-3
    assert mean_delta_e("laser 532", "fourier", m) > 20.0


@pytest.mark.parametrize("light", ["F11", "laser 532", "LED"])
def test_fourier_only_rings_below_zero_for_line_spectra(light):
    # Sun's background alone (no spikes) in the renderer's basis (M = 16, Q = 32 nodes).
    basis = sc.composite_basis(LIGHTS[light], 16, spikes=False)
    coeffs = basis.coefficients_from_emission(sc.WAVELENGTHS, LIGHTS[light]).astype(float)
    background = basis.background_value(coeffs, sc.WAVELENGTHS)
    assert background.min() < -0.005 * LIGHTS[light].max(), background.min()  # F11: -3.0 on a peak of 72.8


def test_spikes_keep_the_f11_background_nonnegative():
    basis = sc.composite_basis(LIGHTS["F11"], 16)
    coeffs = basis.coefficients_from_emission(sc.WAVELENGTHS, LIGHTS["F11"]).astype(float)
    assert basis.background_value(coeffs, sc.WAVELENGTHS).min() >= 0.0


@pytest.mark.parametrize("light", ["F2", "F11"])
def test_composite_16_with_spikes_is_accurate_under_fluorescent_lamps(light):
    de = sc.light_reflectance_delta_e(LIGHTS[light], COLOURS, "composite", 16)
    assert de.mean() < 0.1 and de.max() < 0.5, (de.mean(), de.max())  # 0.05 / 0.43 measured under F11
    assert mean_delta_e(light, "composite", 4) > 3.0  # too few terms for the reflectances


def test_fourier_only_is_ten_times_worse_than_spikes_under_f11():
    assert mean_delta_e("F11", "fourier", 16) > 1.0
    assert mean_delta_e("F11", "fourier", 16) > 10 * mean_delta_e("F11", "composite", 16)


def test_composite_mistakes_led_bands_for_spikes_no_worse_than_today():
    # 19 nm FWHM bands pass the spike test (<= 40 nm wide); their two-point Gauss rule misses the
    # reflectances' slope across the band: M = 16 stays at 1.93 while 32 sampled bins reach 0.41.
    assert_no_worse_than(mean_delta_e("LED", "composite", 16), 1.93, "composite 16 under the LED")


@pytest.mark.xfail(strict=False, reason="composite treats 19 nm LED bands as spikes: 1.93 dE today")
def test_composite_16_is_as_accurate_as_sampled_32_under_led_bands():
    assert mean_delta_e("LED", "composite", 16) <= mean_delta_e("LED", "sampled", 32)


@pytest.mark.parametrize("light", list(LIGHTS))
def test_auto_meets_its_tolerance_in_the_render(light):
    result = render_checker(light, {"representation": "auto"})
    de = sc.checker_delta_e(result, LIGHTS[light])
    assert de.max() <= sc.AUTO_TOLERANCE + 0.05, (sc.auto_choice(result), de.max())
    if light == "laser 532":  # the cheapest exact form of a line is its spike
        assert sc.auto_choice(result).startswith("composite")


@pytest.mark.parametrize("light", list(LIGHTS))
def test_hero_is_unbiased_under_every_light(light):
    # A 1 nm laser line is found by few wavelengths: its error falls about as 1/spp (stratified
    # offsets), 5.8 / 1.6 / 0.31 dE at 64 / 256 / 1024 spp; the broad lights converge by 256.
    spp = 1024 if light == "laser 532" else 256
    de = sc.checker_delta_e(render_checker(light, {"representation": "hero", "samples": 4}, samples=spp), LIGHTS[light])
    assert de.mean() < 0.5, de.mean()


def test_spikes_make_hero_noisier():
    def at_16(light):
        return sc.checker_delta_e(render_checker(light, {"representation": "hero", "samples": 4}, samples=16), LIGHTS[light]).mean()
    assert at_16("F11") > 2 * at_16("D65")


def hero_noise_ratio(wavelengths):
    """Mean error at 4 samples per pixel over the error at 1 (independent samples: about 0.5)."""
    def error(spp):
        return sc.checker_delta_e(render_checker("D65", {"representation": "hero", "samples": wavelengths}, samples=spp),
                                  LIGHTS["D65"]).mean()
    return error(4) / error(1)


@pytest.mark.parametrize("wavelengths", [3, 4, 5, 6, 8])
def test_hero_noise_falls_with_samples(wavelengths):
    # 4 and 8 wavelengths used to stall (R2's x step 0.7549 is almost 3/4, so a pixel's first
    # ~50 samples reused the same wavelengths); the hero offset is now a golden-ratio 1D sample.
    assert hero_noise_ratio(wavelengths) < 0.6
