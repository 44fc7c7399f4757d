"""The per-pixel spectrum pass and the spectral EXR hold the spectral part's spectrum: their
bands, integrated against the CIE 1931 CMFs bin by bin, give the XYZ of the spectral part (and
of Combined where nothing is RGB); band i holds the spectrum at wavelengths_nm[i], in increasing
order, with the values the film and the light give there; the EXR's channel S0.<l>nm holds the
pass's band at l.

A scale (the spectrum 5 % too bright) or a reversed wavelength order breaks the XYZ check (the
bands' XYZ moves) and the band-by-band check against the film's own spectrum.
"""
import pathlib
import shutil
import sys

import numpy as np
import pytest

import morpho_core
import thin_film_reference as reference
from render_scenes import gold_bug_scene

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[2] / "bench"))
sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[2] / "tests" / "blender"))
import stability_chart as sc  # noqa: E402
from spectral_reference import BINS, bin_centres, d65_bin_averages, xyz_of_bands, xyz_of_rgb  # noqa: E402

FILM = [(2.0, 300.0)]   # a 300 nm n = 2 film (TiO2-like) on glass: its reflectance varies 0.01-0.3
GLASS = 1.5


def film_render(**settings):
    """The smooth film on glass under a uniform D65 world (one colour per image, exact at one
    sample per pixel): every pixel is R(0 deg, l) x D65(l)."""
    return sc.film_scene(FILM, GLASS).render({"samples": 1, "max_depth": 2, "spectrum": True, **settings})


def test_wavelengths_are_the_bin_centres_in_increasing_order():
    result = film_render()
    np.testing.assert_allclose(result["wavelengths_nm"], bin_centres(), atol=1e-4)
    assert result["spectrum"].shape == (2, 2, BINS)


def test_film_spectrum_pass_holds_the_films_reflectance_times_the_light_band_by_band():
    result = film_render()
    lam = result["wavelengths_nm"]
    # Airy's single-layer formula in double precision (tests/python/thin_film_reference.py).
    reflectance = 0.5 * (reference.airy("s", 1.0, 2.0, 300.0, GLASS, 0.0, lam) + reference.airy("p", 1.0, 2.0, 300.0, GLASS, 0.0, lam))
    expected = reflectance * d65_bin_averages()
    assert np.ptp(expected) > 0.5 * expected.max()          # a spectrum with a shape: reversal shows
    worst = float(np.max(np.abs(result["spectrum"][0, 0] / expected - 1.0)))
    # Measured 1.6e-6 (the float film solver); a 5 % scale or the order reversed is 5 % / 87 % off.
    assert worst < 2e-5, f"band values off by up to {worst:.2e} (measured 1.6e-6, tolerance 2e-5)"


def test_bands_integrate_to_combined_where_everything_is_spectral():
    result = film_render()
    assert np.all(result["rgb_part"] == 0.0)
    bands, combined = xyz_of_bands(result["spectrum"]), xyz_of_rgb(result["combined"])
    worst = float(np.max(np.abs(bands - combined)) / combined.max())
    assert worst < 1e-5, f"XYZ of the bands vs Combined: {worst:.2e} of the peak (measured 3e-8, tolerance 1e-5)"


def test_bands_integrate_to_the_spectral_part_in_a_hybrid_render():
    result = gold_bug_scene(24, 24).render({"samples": 4, "spectrum": True, "hybrid_passes": True})
    assert result["rgb_part"].max() > 0.1 and result["spectral_part"].max() > 0.1   # both parts present
    bands, spectral = xyz_of_bands(result["spectrum"]), xyz_of_rgb(result["spectral_part"])
    worst = float(np.max(np.abs(bands - spectral)) / spectral.max())
    # Measured 1.3e-7 of the peak; 5 % brighter bands are 5e-2 off, reversed ones 0.31.
    assert worst < 1e-5, f"XYZ of the bands vs the spectral part: {worst:.2e} of the peak (tolerance 1e-5)"
    combined = xyz_of_rgb(result["combined"]) - xyz_of_rgb(result["rgb_part"])
    assert np.max(np.abs(bands - combined)) / combined.max() < 1e-5


def test_spectral_exr_bands_are_the_spectrum_pass_at_the_wavelengths_their_names_give(tmp_path):
    if shutil.which("oiiotool") is None:
        pytest.skip("oiiotool (Debian openimageio-tools) is not installed")
    from exr_channels import read_spectral_exr
    path = tmp_path / "film.exr"
    result = gold_bug_scene(16, 12).render({"samples": 2, "spectrum": True, "spectral_exr": str(path),
                                           "spectral_exr_content": "spectral_part"})  # the part-only layout
    wavelengths, bands, rgb = read_spectral_exr(path)
    np.testing.assert_allclose(wavelengths, result["wavelengths_nm"], atol=1e-4)
    assert (result["spectral_mask"] > 0.5).sum() > 10                     # the film is in the frame
    np.testing.assert_allclose(bands, result["spectrum"], rtol=1e-6, atol=1e-7)
    np.testing.assert_allclose(rgb, result["combined"][..., :3], rtol=1e-6, atol=1e-7)
    # The file on its own: its bands' XYZ is its spectral part's (here Combined minus the RGB
    # elements' share, taken from the render).
    spectral = xyz_of_rgb(rgb) - xyz_of_rgb(result["rgb_part"])
    worst = float(np.max(np.abs(xyz_of_bands(bands) - spectral)) / spectral.max())
    assert worst < 1e-5, f"XYZ of the EXR bands vs the spectral part: {worst:.2e} of the peak (tolerance 1e-5)"
