"""RGB -> spectrum (Jakob-Hanika, Sun) round trips through the morpho_core Python API."""
import numpy as np
import pytest

import morpho_core as mc
from todays_bounds import assert_no_worse_than

NM = np.arange(360.0, 831.0)


def cube(n):
    g = np.linspace(0.0, 1.0, n)
    return np.stack(np.meshgrid(g, g, g, indexing="ij"), axis=-1).reshape(-1, 3)


def rgb_of_reflectances(spectra):
    return np.array([mc.linear_srgb_from_xyz(mc.xyz_from_reflectance(NM, s)) for s in spectra])


def test_jakob_hanika_round_trip_over_the_srgb_gamut():
    rgb = cube(17)  # 4913 colours, faces and corners included
    spectra = mc.spectrum_from_linear_srgb(rgb, NM)
    assert spectra.shape == (len(rgb), len(NM))
    assert spectra.min() >= 0.0 and spectra.max() <= 1.0
    error = np.abs(rgb_of_reflectances(spectra) - rgb).max()
    assert error < 1e-3, error  # measured 2.5e-6 (refined); the table-only fast path is 9.3e-4


def test_sun_round_trip_is_measured():
    rgb = cube(9)
    spectra = mc.spectrum_from_linear_srgb(rgb, NM, method="sun")
    assert spectra.min() >= 0.0 and spectra.max() <= 1.0
    error = np.abs(rgb_of_reflectances(spectra) - rgb).max(axis=1)
    clamped = np.array([mc.sun_clamped_energy(c) for c in rgb])
    assert error[clamped == 0.0].max() < 1e-5  # three Gaussians solve the colour exactly ...
    # ... until the [0, 1] bound bites (docs/SPECTRAL.md: 0.073 today; a bound, not an expected value)
    assert_no_worse_than(float(error.max()), 0.073, "Sun's largest round-trip error on the cube", absolute=0.002)
    np.testing.assert_allclose(spectra[-1], 1.0)  # white is the perfect reflector


def test_illuminants_follow_the_radiometric_convention():
    white = mc.spectrum_from_linear_srgb([1.0, 1.0, 1.0], NM, kind="illuminant")
    d65 = mc.illuminant("D65", NM)
    y_d65 = mc.xyz_from_emission(NM, d65)[1]
    np.testing.assert_allclose(white, d65 / y_d65, rtol=1e-5)
    for method in ("jakob_hanika", "sun"):
        for rgb in ([2.0, 0.5, 0.1], [0.05, 0.3, 4.0], [1.0, 1.0, 1.0]):
            s = mc.spectrum_from_linear_srgb(rgb, NM, method=method, kind="illuminant")
            assert s.min() >= 0.0
            back = mc.linear_srgb_from_xyz(mc.xyz_from_emission(NM, s))
            if method == "jakob_hanika" or mc.sun_clamped_energy(rgb, kind="illuminant") == 0.0:
                np.testing.assert_allclose(back, rgb, atol=1e-5 * max(rgb))


def test_reflectance_input_is_clamped_and_bad_names_rejected():
    np.testing.assert_allclose(mc.spectrum_from_linear_srgb([1.4, -0.2, 0.5], NM),
                               mc.spectrum_from_linear_srgb([1.0, 0.0, 0.5], NM))
    with pytest.raises(ValueError, match="jakob_hanika"):
        mc.spectrum_from_linear_srgb([0.5, 0.5, 0.5], NM, method="smits")
    with pytest.raises(ValueError, match="reflectance"):
        mc.spectrum_from_linear_srgb([0.5, 0.5, 0.5], NM, kind="emission")
    with pytest.raises(ValueError, match="non-finite"):
        mc.spectrum_from_linear_srgb([np.nan, 0.5, 0.5], NM)
    with pytest.raises(ValueError, match="shape"):
        mc.spectrum_from_linear_srgb([0.5, 0.5], NM)


def test_table_coefficients_are_close_to_the_refined_ones():
    for rgb in ([0.8, 0.2, 0.1], [0.1, 0.6, 0.3], [0.3, 0.3, 0.9]):
        fast = np.array(mc.jakob_hanika_coefficients(rgb))
        exact = np.array(mc.jakob_hanika_coefficients(rgb, refined=True))
        assert np.abs(fast - exact).max() < 0.05 * max(1.0, np.abs(exact).max())
