"""Glass, dispersive dielectric, conductor and rough film shading against independent answers:
a glass slab's transmission with all its internal reflections, (1 - F)^2 / (1 - F^2); Fresnel
of a dispersive glass and of gold (Johnson & Christy's table read here) at normal incidence;
a rough film's and a rough conductor's directional albedo in a uniform world (a furnace-type
integral over the GGX lobe with the reference transfer-matrix solver as its Fresnel term).

Every scene is one camera ray onto one surface (or one slab) with a black world or an emitter
on one side, so no light comes back by another path: the Whitted integrator, which splits a
delta lobe deterministically, gives the closed forms to float precision at one sample, and the path
tracer, which picks reflection or refraction at random, converges to the same answers (checked
below against the binomial noise of its estimator).
"""
import math

import numpy as np
import pytest

import morpho_core
import thin_film_reference as reference
from render_scenes import quad_arrays, translation
from spectral_reference import (D65_WORLD, d65_bin_averages, nk_from_table, normal_reflectance, xyz_of_bands,
                                xyz_of_rgb)


def add_quad(scene, z, material, facing_up=True, half=50.0):
    vertices, triangles = quad_arrays(half, z)
    if not facing_up:
        triangles = np.ascontiguousarray(triangles[:, ::-1])
    mesh = scene.add_mesh(f"quad at {z}", vertices, triangles)
    scene.add_instance(mesh, np.eye(4), [scene.add_material(material)])


def looking_down(scene, size=16, height=1.0):
    """An orthographic camera with a tiny footprint: every pixel at normal incidence."""
    scene.set_camera({"type": "ORTHO", "matrix": translation(0, 0, height), "ortho_scale": 0.01,
                      "resolution_x": size, "resolution_y": size, "clip_start": 0.001, "clip_end": 100.0})


WHITE_EMITTER = {"name": "Emitter", "elements": [{"type": "emission", "color": [1, 1, 1], "strength": 1.0}]}
BLACK = {"name": "Black", "elements": [{"type": "diffuse", "color": [0, 0, 0]}]}


def slab_scene(element, thickness=0.2):
    """A white emitter (radiance 1) below a slab of `element` (top face up, bottom face down),
    a black world above: the camera sees the emitter through the slab only."""
    scene = morpho_core.Scene()
    add_quad(scene, -1.0, WHITE_EMITTER)
    add_quad(scene, thickness, {"name": "Top", "elements": [element]})
    add_quad(scene, 0.0, {"name": "Bottom", "elements": [element]}, facing_up=False)
    scene.set_world({"color": [0, 0, 0], "strength": 0.0})
    looking_down(scene)
    return scene


@pytest.mark.parametrize("ior", [1.5, 3.0])
def test_glass_slab_transmits_one_minus_f_squared_over_one_minus_f_squared(ior):
    f = ((ior - 1) / (ior + 1)) ** 2
    expected = (1 - f) ** 2 / (1 - f * f)   # = (1 - F) / (1 + F): every internal reflection summed
    glass = {"type": "glass", "color": [1, 1, 1], "ior": ior}
    image = slab_scene(glass).render({"samples": 1, "max_depth": 16, "integrator": "whitted"})["combined"][..., :3]
    worst = float(np.max(np.abs(image / expected - 1.0)))
    # Measured 2.7e-6 (n = 1.5) and 2.3e-7 (n = 3, F = 0.25: a single pass would be 6 % darker).
    assert worst < 3e-5, f"slab transmission {image.mean():.6f} vs {expected:.6f} (error {worst:.1e}, tolerance 3e-5)"


@pytest.mark.parametrize("ior", [1.5, 3.0])
def test_path_traced_glass_slab_converges_to_the_same_transmission(ior):
    """The path tracer chooses reflect / refract with the Fresnel probability at every face, so a
    sample of a white slab over a radiance-1 emitter is 1 (it got out below and hit the emitter) or 0:
    a Bernoulli variable of mean (1 - F) / (1 + F). Its mean over N samples has standard deviation
    sqrt(p (1 - p) / N); the test allows 5 of them."""
    f = ((ior - 1) / (ior + 1)) ** 2
    expected = (1 - f) / (1 + f)
    glass = {"type": "glass", "color": [1, 1, 1], "ior": ior}
    samples = 64
    image = slab_scene(glass).render({"samples": samples, "max_depth": 16, "integrator": "path",
                                      "sample_clamp_indirect": 0.0})["combined"][..., :3]
    n = image.shape[0] * image.shape[1] * samples
    sigma = math.sqrt(expected * (1 - expected) / n)
    mean = float(image[..., 1].mean())
    assert abs(mean - expected) < 5 * sigma, f"path-traced slab {mean:.5f} vs {expected:.5f} (5 sigma = {5 * sigma:.5f})"


# A dispersive flint-like glass of high index (Cauchy 2.3 + 0.03 um^2 / l^2: 2.49 at 400 nm,
# 2.36 at 700 nm): Fresnel at normal incidence falls from 18.6 % to 16.3 % across the range.
CAUCHY_NM = np.arange(360.0, 831.0, 10.0)
CAUCHY_N = 2.3 + 0.03 / (CAUCHY_NM / 1000.0) ** 2
DISPERSIVE = {"type": "spectral_dielectric",
              "n": {"wavelengths_nm": CAUCHY_NM.tolist(), "n": CAUCHY_N.tolist(), "k": [0.0] * len(CAUCHY_NM)}}


def dispersive_fresnel(wavelengths_nm):
    return normal_reflectance(np.interp(wavelengths_nm, CAUCHY_NM, CAUCHY_N))


def test_dispersive_dielectric_reflects_its_fresnel_per_wavelength():
    scene = morpho_core.Scene()
    add_quad(scene, -1.0, BLACK)              # hides the world below the glass
    add_quad(scene, 0.0, {"name": "Flint", "elements": [DISPERSIVE]})
    scene.set_world(D65_WORLD)
    looking_down(scene, size=2)
    result = scene.render({"samples": 1, "max_depth": 4, "spectrum": True, "integrator": "whitted"})
    expected = dispersive_fresnel(result["wavelengths_nm"]) * d65_bin_averages()
    worst = float(np.max(np.abs(result["spectrum"][0, 0] / expected - 1.0)))
    # Measured 1.4e-6; n(l) read in reverse order is 13 % off.
    assert worst < 2e-5, f"reflected spectrum off by {worst:.1e} of F(l) x D65 (tolerance 2e-5)"


def test_dispersive_dielectric_transmits_one_minus_f_per_wavelength():
    """Transmission continues for one wavelength per sample, weighted by the number of bins: on
    average band i carries (1 - F_i) times the emitter's spectrum (the RGB white's)."""
    scene = morpho_core.Scene()
    add_quad(scene, -1.0, WHITE_EMITTER)
    add_quad(scene, 0.0, {"name": "Flint", "elements": [DISPERSIVE]})
    scene.set_world({"color": [0, 0, 0], "strength": 0.0})
    looking_down(scene)
    result = scene.render({"samples": 64, "max_depth": 4, "spectrum": True})
    lam = result["wavelengths_nm"]
    white = morpho_core.spectrum_values({"kind": "rgb", "rgb": [1, 1, 1], "type": "illuminant"}, lam)
    expected = xyz_of_bands((1.0 - dispersive_fresnel(lam)) * white)
    measured = xyz_of_rgb(result["combined"]).reshape(-1, 3).mean(axis=0)
    error = np.abs(measured / expected - 1.0)
    # Measured (seeds 0-3): X 0.4 %, Y 0.8 %, Z 1.4 % (the wavelength choice's noise and the
    # white's bin averages vs centre values); (1 - F) applied twice would be 17 % darker.
    assert error.max() < 0.04, f"XYZ {measured} vs {expected} (errors {error}, tolerance 4 %)"


GOLD = "au_johnson_christy1972"


def test_smooth_gold_reflects_the_fresnel_of_its_optical_constants():
    scene = morpho_core.Scene()
    add_quad(scene, 0.0, {"name": "Gold", "elements": [{"type": "conductor", "n": "Au", "roughness": 0.0}]})
    scene.set_world(D65_WORLD)
    looking_down(scene, size=2)
    result = scene.render({"samples": 1, "max_depth": 4, "spectrum": True})
    lam = result["wavelengths_nm"]
    expected = normal_reflectance(nk_from_table(GOLD, lam)) * d65_bin_averages()
    worst = float(np.max(np.abs(result["spectrum"][0, 0] / expected - 1.0)))
    # Measured 1.4e-6; copper's constants instead of gold's are 1.5-37 % off.
    assert worst < 2e-5, f"gold's reflected spectrum off by {worst:.1e} (tolerance 2e-5)"
    # Its colour against the 1 nm reference: R(l) x D65 integrated against the CMFs.
    wl = np.arange(380.0, 781.0, 1.0)
    reference_xyz = (normal_reflectance(nk_from_table(GOLD, wl)) * morpho_core.illuminant("D65", wl)) @ morpho_core.cmf(wl)
    reference_xyz /= (morpho_core.illuminant("D65", wl) @ morpho_core.cmf(wl))[1]
    measured = xyz_of_rgb(result["combined"][0, 0])
    error = np.abs(measured / reference_xyz - 1.0)
    # Measured: the 16 bins are 0.17-0.31 % from the 1 nm integral (X, Y, Z).
    assert error.max() < 0.01, f"gold XYZ {measured} vs 1 nm reference {reference_xyz} (tolerance 1 %)"


def film_reflectance(wavelengths_nm, theta, layers, substrate):
    """Unpolarised R of a stack from the reference transfer-matrix solver (Byrnes)."""
    n_list = [1.0] + [n for n, _ in layers] + [substrate]
    d_list = [d for _, d in layers]
    return 0.5 * (reference.tmm("s", n_list, d_list, theta, wavelengths_nm)[0]
                  + reference.tmm("p", n_list, d_list, theta, wavelengths_nm)[0])


def ggx_albedo_with_fresnel(wavelengths_nm, alpha, fresnel, steps=2000):
    """Directional albedo at normal view of a GGX lobe (separable Smith) with a Fresnel term
    fresnel(wavelengths, theta_h): with wo = n, wi is wo mirrored about h, theta_i = 2 theta_h,
    dw_i = 4 cos(theta_h) dw_h, so albedo = integral of D(h) G1(wi) F(theta_h) cos(theta_h)
    dw_h over theta_h < 45 deg."""
    theta = (np.arange(steps) + 0.5) / steps * (np.pi / 4)
    c, a2 = np.cos(theta), alpha * alpha
    d = a2 / (np.pi * (c * c * (a2 - 1) + 1) ** 2)
    zi = np.cos(2 * theta)
    g1 = 2 / (1 + np.sqrt(1 + a2 * (1 - zi * zi) / (zi * zi)))
    weights = d * g1 * c * np.sin(theta) * 2 * np.pi * (np.pi / 4 / steps)
    return weights @ np.array([fresnel(wavelengths_nm, t) for t in theta])


def rough_plane_in_d65(element):
    scene = morpho_core.Scene()
    add_quad(scene, 0.0, {"name": "Rough", "elements": [element]})
    scene.set_world(D65_WORLD)
    looking_down(scene, size=8, height=3.0)
    return scene.render({"samples": 64, "spectrum": True})


ROUGH_CASES = {
    # A 400 nm n = 1.5 film on an absorbing substrate (n = 0.5 + 2.5i), roughness 0.4.
    "film": ({"type": "thin_film", "layers": [{"n": 1.5, "thickness_nm": 400.0}], "substrate": complex(0.5, 2.5),
              "roughness": 0.4},
             lambda lam, t: film_reflectance(lam, t, [(1.5, 400.0)], complex(0.5, 2.5))),
    # Gold, roughness 0.3: a film without layers on the gold substrate.
    "gold": ({"type": "conductor", "n": "Au", "roughness": 0.3},
             lambda lam, t: film_reflectance(lam, t, [], nk_from_table(GOLD, lam))),
}


@pytest.mark.parametrize("case", list(ROUGH_CASES))
def test_rough_film_and_conductor_reflect_their_directional_albedo_in_a_uniform_world(case):
    element, fresnel = ROUGH_CASES[case]
    result = rough_plane_in_d65(element)
    lam = result["wavelengths_nm"]
    albedo = ggx_albedo_with_fresnel(lam, element["roughness"] ** 2, fresnel)
    assert 0.0 < albedo.min() and albedo.max() < 1.0       # the lobe loses energy (single scattering)
    measured = result["spectrum"].reshape(-1, len(lam)).mean(axis=0)
    worst = float(np.max(np.abs(measured / (albedo * d65_bin_averages()) - 1.0)))
    # Measured 0.05 % (film) and 0.03 % (gold) at 8 x 8 pixels x 64 spp, up to 0.17 % over seeds
    # 0-2 (world light by MIS of cosine and GGX samples); albedo 0.59-0.77 (film), 0.40-0.97 (gold).
    assert worst < 0.006, f"{case}: band albedo off by {worst:.2%} of the GGX integral (tolerance 0.6 %)"
