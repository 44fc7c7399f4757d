"""Independent spectral references for render tests: the sampled representation's bins, D65 as
the render's light sees it, XYZ of band values, and complex indices read from the CSV tables
themselves (core/data) rather than through the core."""
import csv
import pathlib
import sys

import numpy as np

import morpho_core

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[2] / "bench"))
from metrics import XYZ_FROM_LINEAR_SRGB  # noqa: E402

DATA = pathlib.Path(__file__).resolve().parents[2] / "core" / "data"
LAMBDA_MIN, LAMBDA_MAX, BINS = 380.0, 780.0, 16   # the render's default spectral settings
D65_WORLD = {"color": [1, 1, 1], "strength": 1.0, "spectrum": {"kind": "illuminant", "name": "D65"}}


def bin_edges(bins=BINS):
    return np.linspace(LAMBDA_MIN, LAMBDA_MAX, bins + 1)


def bin_centres(bins=BINS):
    edges = bin_edges(bins)
    return 0.5 * (edges[:-1] + edges[1:])


def bin_cmf_weights(bins=BINS, step_nm=0.25):
    """(3, bins): the CIE 1931 CMFs integrated over each bin (trapezoids): the sampled
    representation's XYZ (docs/SPECTRAL.md), computed here from the CIE table."""
    weights = []
    for a, b in zip(bin_edges(bins)[:-1], bin_edges(bins)[1:]):
        grid = np.linspace(a, b, int(round((b - a) / step_nm)) + 1)
        weights.append(np.trapz(morpho_core.cmf(grid), grid, axis=0))
    return np.array(weights).T


def xyz_of_bands(spectrum, bins=BINS):
    return np.asarray(spectrum, float) @ bin_cmf_weights(bins).T


def xyz_of_rgb(rgb):
    return np.asarray(rgb, float)[..., :3] @ XYZ_FROM_LINEAR_SRGB.T


def d65_luminance_one(wavelengths_nm):
    """D65 scaled to luminance 1 over the CIE range 360-830 nm (a light's or world's spectrum
    is normalised so, docs/ARCHITECTURE.md)."""
    wl = np.arange(360.0, 830.5, 0.5)
    luminance = np.trapz(morpho_core.illuminant("D65", wl) * morpho_core.cmf(wl)[:, 1], wl)
    return morpho_core.illuminant("D65", np.asarray(wavelengths_nm, float)) / luminance


def d65_bin_averages(bins=BINS):
    """The sampled form of a D65 world of strength 1: D65 (luminance 1) averaged over each bin
    (lights are box-filtered, reflectances point-sampled at the bin centres)."""
    averages = []
    for a, b in zip(bin_edges(bins)[:-1], bin_edges(bins)[1:]):
        grid = np.linspace(a, b, int(round((b - a) / 0.5)) + 1)
        averages.append(np.trapz(d65_luminance_one(grid), grid) / (b - a))
    return np.array(averages)


def nk_from_table(name, wavelengths_nm):
    """n + ik linearly interpolated in a core/data CSV (e.g. 'au_johnson_christy1972')."""
    rows = [row for row in csv.reader(line for line in (DATA / f"{name}.csv").read_text().splitlines()
                                      if line and not line.startswith("#"))]
    table = np.array([[float(v) for v in row] for row in rows[1:]])
    wl = np.asarray(wavelengths_nm, float)
    return np.interp(wl, table[:, 0], table[:, 1]) + 1j * np.interp(wl, table[:, 0], table[:, 2])


def normal_reflectance(n, ambient=1.0):
    """|(n0 - n) / (n0 + n)|^2: Fresnel at normal incidence, dielectric or conductor (n + ik)."""
    n = np.asarray(n, complex)
    return np.abs((ambient - n) / (ambient + n)) ** 2
