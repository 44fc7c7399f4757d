"""Furnace tests of the path integrator with closed forms.

A camera inside a closed surface that emits E and reflects with Lambertian albedo rho sees the
same radiance everywhere: L = E + rho L, so L = E / (1 - rho) (any closed enclosure, any
tessellation). With Cycles' bounce cap b the series stops after the light of b + 1 scatterings:
L = E (1 + rho + ... + rho^(b+1)). Per RGB channel in the RGB modes; per wavelength for spectral
rho(lambda), E(lambda), compared through XYZ(E / (1 - rho)).
"""
import numpy as np
import pytest

import morpho_core
from render_scenes import uv_sphere

SIZE = 24
UNLIMITED = {"max_bounces": 1024, "diffuse_bounces": 1024, "sample_clamp_indirect": 0.0}
LINEAR_SRGB_FROM_XYZ = np.array([[3.240454162, -1.537138513, -0.498531410],
                                 [-0.969266031, 1.876010845, 0.041556018],
                                 [0.055643431, -0.204025914, 1.057225188]])


def furnace_scene(elements):
    scene = morpho_core.Scene()
    v, t, _ = uv_sphere(2.0, 16, 32)  # flat shaded: the Lambertian closed form holds exactly
    mat = scene.add_material({"name": "Furnace", "elements": elements})
    scene.add_instance(scene.add_mesh("sphere", v, t), np.eye(4), [mat])
    scene.set_world({"color": [0, 0, 0]})
    scene.set_camera({"type": "PERSP", "matrix": np.eye(4), "lens": 20.0, "resolution_x": SIZE, "resolution_y": SIZE})
    return scene


def mean_rgb(result):
    assert result["stats"]["dropped_samples"] == 0
    return result["combined"][..., :3].reshape(-1, 3).mean(axis=0)


def truncated_series(emission, albedo, bounces):
    return emission * sum(albedo ** i for i in range(bounces + 2))


RHO = np.array([0.5, 0.7, 0.85])
E = np.array([0.2, 0.3, 0.1])
RGB_FURNACE = [{"type": "diffuse", "color": RHO.tolist()}, {"type": "emission", "color": E.tolist(), "strength": 1.0}]


@pytest.mark.parametrize("mode", ["rgb", "hybrid"])
def test_rgb_furnace_sees_emission_over_one_minus_albedo(mode):
    got = mean_rgb(furnace_scene(RGB_FURNACE).render(dict(UNLIMITED, samples=64, mode=mode)))
    np.testing.assert_allclose(got, E / (1 - RHO), rtol=0.01)


@pytest.mark.parametrize("bounces", [0, 1, 3])
def test_bounce_cap_truncates_the_series(bounces):
    settings = {"samples": 16, "max_bounces": bounces, "diffuse_bounces": 1024, "mode": "rgb"}
    got = mean_rgb(furnace_scene(RGB_FURNACE).render(settings))
    np.testing.assert_allclose(got, truncated_series(E, RHO, bounces), rtol=0.005)
    # The diffuse cap truncates the same way.
    settings = {"samples": 16, "max_bounces": 1024, "diffuse_bounces": bounces, "mode": "rgb"}
    np.testing.assert_allclose(mean_rgb(furnace_scene(RGB_FURNACE).render(settings)), truncated_series(E, RHO, bounces), rtol=0.005)


def expected_spectral_rgb(emission_desc, strength, reflectance_desc):
    lam = np.arange(380.0, 781.0)
    e = morpho_core.spectrum_values(emission_desc, lam)
    rho = morpho_core.spectrum_values(reflectance_desc, lam)
    cmf = morpho_core.cmf(lam)  # the render integrates over 380-780 nm
    e = e * strength / float(e @ cmf[:, 1])  # emission spectra are normalised to luminance 1
    return LINEAR_SRGB_FROM_XYZ @ (cmf.T @ (e / (1.0 - rho)))


REFLECTANCE = {"kind": "sum", "parts": [{"kind": "constant", "value": 0.3},
                                        {"kind": "gaussian", "center_nm": 560.0, "width_nm": 60.0, "height": 0.55}]}
EMISSION = {"kind": "blackbody", "temperature": 4500.0}


@pytest.mark.parametrize("mode", ["hybrid", "spectral"])
def test_spectral_furnace_matches_the_per_wavelength_closed_form(mode):
    elements = [{"type": "spectral_diffuse", "reflectance": REFLECTANCE},
                {"type": "emission", "spectrum": EMISSION, "strength": 0.4}]
    settings = dict(UNLIMITED, samples=32, mode=mode, spectral={"representation": "sampled", "samples": 80})
    got = mean_rgb(furnace_scene(elements).render(settings))
    np.testing.assert_allclose(got, expected_spectral_rgb(EMISSION, 0.4, REFLECTANCE), rtol=0.015)
