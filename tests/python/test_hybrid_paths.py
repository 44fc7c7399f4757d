"""The hybrid colour along stochastic paths converges to its recursive definition.

1. A closed furnace whose material has an RGB diffuse element, a spectral diffuse element and an
   RGB emission: the hybrid radiance solves a small linear system (the RGB part gathers
   RGB(L) = r + M s, the spectral part gathers Spec(L) = U r + s with U the smooth basis, the
   emission keeps both forms), and the render converges to that solution.
2. A film sphere next to a red wall (the film reflects the wall, the wall receives the film's
   coloured light): hybrid's error against full spectral shrinks with the sample count to a floor,
   the metamer bias of computing the RGB elements in RGB (bench/hybrid_conversion_bias.py at
   1024 spp: 0.6 % of the image's RMS on 4x4 blocks at 16 bins; RGB mode 4.9 %).
"""
import pathlib

import numpy as np
import pytest

import morpho_core
from render_scenes import quad_arrays, rotation_x, translation, uv_sphere

LINEAR_SRGB_FROM_XYZ = np.array([[3.240454162, -1.537138513, -0.498531410],
                                 [-0.969266031, 1.876010845, 0.041556018],
                                 [0.055643431, -0.204025914, 1.057225188]])
BINS = 16
DATA = pathlib.Path(__file__).resolve().parents[2] / "core" / "data"
LAM = np.arange(360.0, 831.0)


def smooth_basis_bins():
    """(BINS, 3): S_c = D65n rho_c averaged over each render bin (the render's U)."""
    table = np.loadtxt(DATA / "smooth_rgb_basis.csv", delimiter=",", comments="#", skiprows=6)
    d65 = morpho_core.illuminant("D65", LAM)
    d65n = d65 / float(d65 @ morpho_core.cmf(LAM)[:, 1])
    return np.stack([morpho_core.sampled_from_spectrum(LAM, d65n * np.interp(LAM, table[:, 0], table[:, 1 + c]),
                                                       380.0, 780.0, BINS, "box") for c in range(3)], 1)


def furnace_render(c, f_desc, emission, settings):
    scene = morpho_core.Scene()
    v, t, _ = uv_sphere(2.0, 12, 24)
    mat = scene.add_material({"elements": [{"type": "diffuse", "color": list(c)},
                                           {"type": "spectral_diffuse", "reflectance": f_desc},
                                           {"type": "emission", "color": list(emission), "strength": 1.0}]})
    scene.add_instance(scene.add_mesh("sphere", v, t), np.eye(4), [mat])
    scene.set_world({"color": [0, 0, 0]})
    scene.set_camera({"type": "PERSP", "matrix": np.eye(4), "lens": 20.0, "resolution_x": 16, "resolution_y": 16})
    result = scene.render(dict({"samples": 64, "max_bounces": 1024, "diffuse_bounces": 1024, "sample_clamp_indirect": 0,
                                "spectral": {"samples": BINS}}, **settings))
    assert result["stats"]["dropped_samples"] == 0
    return result["combined"][..., :3].reshape(-1, 3).mean(axis=0)


def hybrid_furnace_solution(c, f_desc, emission):
    c, emission = np.asarray(c, float), np.asarray(emission, float)
    centres = morpho_core.spectral_grid_centers(380.0, 780.0, BINS)
    f = morpho_core.spectrum_values(f_desc, centres)
    m = LINEAR_SRGB_FROM_XYZ @ morpho_core.xyz_weights(380.0, 780.0, BINS)  # spectral part -> RGB
    u = smooth_basis_bins()                                                   # RGB part -> spectrum
    dense = morpho_core.spectrum_from_linear_srgb(emission, LAM, "jakob_hanika", "illuminant")
    emission_spectral = morpho_core.sampled_from_spectrum(LAM, dense, 380.0, 780.0, BINS, "box")
    # r = c (E + r + M s), s = f (S_E + U r + s): the RGB element takes the emission's RGB form,
    # the spectral element its spectral form.
    a = np.block([[np.eye(3) - np.diag(c), -np.diag(c) @ m], [-np.diag(f) @ u, np.eye(BINS) - np.diag(f)]])
    b = np.concatenate([c * emission, f * emission_spectral])
    x = np.linalg.solve(a, b)
    r, s = x[:3], x[3:]
    return emission + r + m @ s  # the camera sees the emission in its RGB form and both parts


FURNACE = dict(c=(0.35, 0.1, 0.05), f_desc={"kind": "gaussian", "center_nm": 520.0, "width_nm": 40.0, "height": 0.5},
               emission=(0.3, 0.25, 0.4))


def test_hybrid_furnace_converges_to_the_recursive_definition():
    got = furnace_render(**FURNACE, settings={"mode": "hybrid", "samples": 128})
    np.testing.assert_allclose(got, hybrid_furnace_solution(**FURNACE), rtol=0.01)


def film_and_wall_scene(size=(32, 24)):
    scene = morpho_core.Scene()
    gv, gt = quad_arrays(half=6.0, z=-1.0)
    grey = scene.add_material({"elements": [{"type": "diffuse", "color": [0.5, 0.5, 0.5]}]})
    scene.add_instance(scene.add_mesh("ground", gv, gt), np.eye(4), [grey])
    wv, wt = quad_arrays(half=2.0, z=0.0)
    red = scene.add_material({"elements": [{"type": "diffuse", "color": [0.8, 0.08, 0.05]}]})
    wall = rotation_x(np.pi / 2)
    wall[:3, 3] = (0.0, 1.3, 0.8)
    scene.add_instance(scene.add_mesh("wall", wv, wt), wall, [red])
    sv, st, sn = uv_sphere(0.9, 24, 48)
    film = scene.add_material({"elements": [{"type": "thin_film", "preset": "gold_500nm_on_copper", "roughness": 0.15}]})
    scene.add_instance(scene.add_mesh("ball", sv, st, corner_normals=sn), np.eye(4), [film])
    scene.add_light({"type": "AREA", "matrix": translation(-1.5, -1.0, 3.5), "energy": 300.0, "size": 2.0})
    scene.set_world({"color": [0.2, 0.22, 0.25]})
    camera = rotation_x(1.2)
    camera[:3, 3] = (0.0, -4.5, 1.2)
    scene.set_camera({"type": "PERSP", "matrix": camera, "lens": 35.0, "resolution_x": size[0], "resolution_y": size[1]})
    return scene


def block_means(image, block=4):
    h, w = image.shape[0] // block * block, image.shape[1] // block * block
    return image[:h, :w, :3].reshape(h // block, block, w // block, block, 3).mean(axis=(1, 3))


def test_film_and_wall_hybrid_error_shrinks_with_samples_to_a_small_floor():
    """err^2 = bias^2 + var_hybrid(N) + var_reference per image block: pairs of renders with other
    seeds measure each variance, so the bias is measured, not lost in the noise."""
    def render(mode, samples, seed):
        settings = {"max_bounces": 8, "spectral": {"samples": BINS}, "mode": mode, "samples": samples, "seed": seed}
        return block_means(film_and_wall_scene().render(settings)["combined"])
    reference, reference_2 = render("spectral", 256, 1), render("spectral", 256, 2)
    low, high, high_2 = render("hybrid", 16, 3), render("hybrid", 256, 4), render("hybrid", 256, 5)
    var_reference = np.mean((reference - reference_2) ** 2) / 2
    var_high = np.mean((high - high_2) ** 2) / 2
    bias2 = np.mean((high - reference) ** 2) - var_high - var_reference
    var_low = np.mean((low - reference) ** 2) - bias2 - var_reference
    scale = float(np.sqrt(np.mean(reference ** 2)))
    bias = float(np.sqrt(max(bias2, 0.0)))
    print(f"film+wall (4x4 blocks): bias {bias:.5f} = {bias / scale:.3%} of the image rms {scale:.3f}; "
          f"noise rms 16 spp {np.sqrt(var_low):.5f}, 256 spp {np.sqrt(var_high):.5f} (ratio of variances "
          f"{var_low / var_high:.1f}, 1/N predicts 16)")
    assert 8.0 < var_low / var_high < 32.0   # the noise falls like 1/N ...
    # ... to a floor: the metamer bias of computing the RGB wall and ground in RGB (the red wall's
    # interreflections multiply RGB reflectances, not spectra). The film itself is spectral: the
    # RGB mode, which reduces the film to RGB too, sits much further from full spectral.
    assert bias < 0.02 * scale
    rgb, rgb_2 = render("rgb", 256, 6), render("rgb", 256, 7)
    var_rgb = np.mean((rgb - rgb_2) ** 2) / 2
    bias_rgb = float(np.sqrt(max(np.mean((rgb - reference) ** 2) - var_rgb - var_reference, 0.0)))
    print(f"film+wall: RGB mode bias {bias_rgb:.5f} = {bias_rgb / scale:.3%}")
    assert bias_rgb > 2.0 * bias
