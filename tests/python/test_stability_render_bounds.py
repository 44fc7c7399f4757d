"""Every render pass stays in bounds on the failure cases, in every representation: no NaN, no
negative energy (RGB passes are realisable colours: XYZ >= 0; the spectrum pass >= 0), no
dropped samples; the composite representation's energy clamp is reported and bounded.

Scenes: the ColorChecker under line spectra, a 5 um film at normal and a 1 um film at grazing
incidence, a film seen from inside glass (total internal reflection), a dispersive glass ball
(refraction, internal reflection) under F11 and the RGB LED (bench/stability_chart.py).
"""
import pathlib
import sys

import numpy as np
import pytest

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[2] / "bench"))
import stability_chart as sc  # noqa: E402

LIGHTS = sc.spiky_lights()
SCENES = {
    "checker F11": lambda: sc.checker_scene(LIGHTS["F11"]),
    "checker LED": lambda: sc.checker_scene(LIGHTS["LED"]),
    "checker laser": lambda: sc.checker_scene(LIGHTS["laser 532"]),
    "film 5 um": lambda: sc.film_scene([(1.5, 5000.0)]),
    "film 1 um at 89.9 deg": lambda: sc.film_scene([(1.5, 1000.0)], angle_deg=89.9),
    "film inside glass": lambda: sc.film_scene([(1.33, 5000.0)], 1.0, 1.5, 60.0),
    "glass ball F11": lambda: sc.glass_scene({"kind": "illuminant", "name": "F11"}),
    "glass ball LED": lambda: sc.glass_scene(sc.tabulated(LIGHTS["LED"])),
}
CONFIGS = {  # render settings; "default" is what a Blender user gets (hybrid, sampled 16)
    "default": {},
    "auto": {"spectral": {"representation": "auto"}},
    "spectral mode": {"mode": "spectral"},
    "hero 4": {"spectral": {"representation": "hero", "samples": 4}},
    "composite 8": {"spectral": {"representation": "composite", "fourier_terms": 8}},
    "fourier only 16": {"spectral": {"representation": "composite", "fourier_terms": 16, "max_spikes": 0}},
}


def render(scene, config, samples=4):
    return SCENES[scene]().render({"samples": samples, "max_depth": 8, "spectrum": True, **CONFIGS[config]})


@pytest.mark.parametrize("config", list(CONFIGS))
@pytest.mark.parametrize("scene", list(SCENES))
def test_every_pass_is_finite_and_a_realisable_colour(scene, config):
    result = render(scene, config)
    bounds = sc.pass_bounds(result)
    assert bounds["finite"], bounds
    assert bounds["min_xyz"] >= -1e-6 * bounds["peak_y"], bounds
    assert bounds["dropped"] == 0
    assert result["stats"]["spectral_share"] > 0.0  # every scene here does spectral work


@pytest.mark.parametrize("config", ["default", "auto", "spectral mode", "hero 4"])
@pytest.mark.parametrize("scene", list(SCENES))
def test_spectrum_pass_is_nonnegative_for_sampled_and_hero(scene, config):
    result = render(scene, config)
    if sc.auto_choice(result).startswith("composite"):
        pytest.skip("auto chose the composite representation here; see the composite tests")
    assert sc.pass_bounds(result)["min_spectrum"] >= 0.0
    assert result["stats"]["clamped_spectral_energy"] == 0.0  # nothing to clamp: products of spectra >= 0


@pytest.mark.parametrize("scene, config, largest", [
    ("checker F11", "composite 8", 0.01),      # 2.6e-3 measured
    ("checker F11", "fourier only 16", 0.06),  # 0.029: Sun's background rings below zero
    ("checker LED", "composite 8", 0.08),      # 0.040
    ("glass ball F11", "composite 8", 1e-3),  # 1.1e-4
])
def test_composite_clamping_is_reported_and_bounded(scene, config, largest):
    result = render(scene, config, samples=1)
    clamped = result["stats"]["clamped_spectral_energy"]
    assert clamped > 0.0
    assert sc.pass_bounds(result)["clamped_fraction"] < largest


def test_composite_clamping_is_negligible_with_enough_terms_under_f11():
    result = render("checker F11", "composite 8", samples=1)
    fine = sc.checker_scene(LIGHTS["F11"]).render({"samples": 1, "spectrum": True,
                                                   "spectral": {"representation": "composite", "fourier_terms": 16}})
    assert sc.pass_bounds(fine)["clamped_fraction"] < 1e-3  # 4e-5 measured
    assert sc.pass_bounds(fine)["clamped_fraction"] < sc.pass_bounds(result)["clamped_fraction"]


@pytest.mark.parametrize("scene, spectral", [
    ("checker F11", {"representation": "composite", "fourier_terms": 16, "max_spikes": 0}),
    ("checker LED", {"representation": "composite", "fourier_terms": 16}),
    ("glass ball F11", {"representation": "composite", "fourier_terms": 8, "max_spikes": 0}),
])
def test_composite_spectrum_pass_is_nonnegative(scene, spectral):
    result = SCENES[scene]().render({"samples": 4, "spectrum": True, "spectral": spectral})
    assert sc.pass_bounds(result)["min_spectrum"] >= 0.0


def test_composite_clamp_makes_the_nodes_nonnegative_with_the_renderers_least_squares_basis():
    # F11 without spikes in the renderer's basis (M = 16, Q = 32 nodes): one clamp-and-project pass
    # left -1.55 at a node; the clamp now alternates projections until every node is >= 0. Between
    # nodes a cosine series may still dip, which is why the spectrum pass clamps its channels.
    basis = sc.composite_basis(LIGHTS["F11"], 16, spikes=False)
    coeffs = basis.coefficients_from_emission(sc.WAVELENGTHS, LIGHTS["F11"]).astype(float)
    nodes = np.asarray(basis.evaluation_wavelengths, float)[:32]
    assert basis.background_value(coeffs, nodes).min() < -1.0  # the ringing the clamp must remove
    clamped, energy = basis.clamp_nonnegative(coeffs)
    values = basis.background_value(np.asarray(clamped, float), nodes)
    assert energy > 0.0
    assert values.min() >= -1e-5 * values.max()


def test_composite_clamp_makes_the_nodes_nonnegative_when_q_equals_m():
    # What the clamp was designed for (docs/SPECTRAL.md): with Q = M the series interpolates
    # its nodes, and one clamp-and-project pass makes every node value >= 0.
    import morpho_core
    lines = np.array([], float)
    basis = morpho_core.CompositeBasis(16, lines, sc.LAMBDA_MIN, sc.LAMBDA_MAX, 16)
    coeffs = basis.coefficients_from_emission(sc.WAVELENGTHS, LIGHTS["F11"]).astype(float)
    clamped, energy = basis.clamp_nonnegative(coeffs)
    nodes = np.asarray(basis.evaluation_wavelengths, float)
    assert energy > 0.0
    assert basis.background_value(np.asarray(clamped, float), nodes).min() >= -1e-5
