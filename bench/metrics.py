"""Colour-difference metrics for accuracy tests and benchmarks: CIELAB and CIEDE2000.

CIEDE2000 follows Sharma, Wu and Dalal, "The CIEDE2000 Color-Difference Formula:
Implementation Notes, Supplementary Test Data, and Mathematical Observations", Color Research
& Application 30(1), 2005, eq. (1)-(17); tests/python/test_metrics.py checks it against the
paper's test pairs.
"""
import numpy as np

D65_WHITE_XYZ = np.array([0.95047, 1.0, 1.08883])
XYZ_FROM_LINEAR_SRGB = np.array([[0.412456439, 0.357576078, 0.180437483],
                                 [0.212672851, 0.715152155, 0.072174993],
                                 [0.019333896, 0.119192026, 0.950304079]])


def lab_from_xyz(xyz, white=D65_WHITE_XYZ):
    """CIE 1976 L*a*b* of (..., 3) XYZ relative to `white`."""
    t = np.asarray(xyz, float) / white
    delta = 6.0 / 29.0
    f = np.where(t > delta ** 3, np.cbrt(np.maximum(t, 0.0)), t / (3 * delta ** 2) + 4.0 / 29.0)
    return np.stack([116 * f[..., 1] - 16, 500 * (f[..., 0] - f[..., 1]), 200 * (f[..., 1] - f[..., 2])], -1)


def lab_from_linear_srgb(rgb, white_luminance=1.0):
    """L*a*b* of linear sRGB values; `white_luminance` is the Y that maps to L* = 100."""
    xyz = np.asarray(rgb, float)[..., :3] @ XYZ_FROM_LINEAR_SRGB.T
    return lab_from_xyz(xyz / white_luminance)


def delta_e2000(lab1, lab2, kl=1.0, kc=1.0, kh=1.0):
    """CIEDE2000 colour difference of (..., 3) Lab arrays."""
    L1, a1, b1 = np.moveaxis(np.asarray(lab1, float), -1, 0)
    L2, a2, b2 = np.moveaxis(np.asarray(lab2, float), -1, 0)
    c1, c2 = np.hypot(a1, b1), np.hypot(a2, b2)
    c_bar7 = ((c1 + c2) / 2) ** 7
    g = 0.5 * (1 - np.sqrt(c_bar7 / (c_bar7 + 25.0 ** 7)))
    a1p, a2p = (1 + g) * a1, (1 + g) * a2
    c1p, c2p = np.hypot(a1p, b1), np.hypot(a2p, b2)
    h1p = np.degrees(np.arctan2(b1, a1p)) % 360
    h2p = np.degrees(np.arctan2(b2, a2p)) % 360
    h1p = np.where((a1p == 0) & (b1 == 0), 0.0, h1p)
    h2p = np.where((a2p == 0) & (b2 == 0), 0.0, h2p)

    dLp = L2 - L1
    dCp = c2p - c1p
    dh = h2p - h1p
    dh = np.where(dh > 180, dh - 360, np.where(dh < -180, dh + 360, dh))
    dh = np.where(c1p * c2p == 0, 0.0, dh)
    dHp = 2 * np.sqrt(c1p * c2p) * np.sin(np.radians(dh) / 2)

    Lp = (L1 + L2) / 2
    Cp = (c1p + c2p) / 2
    hsum = h1p + h2p
    hp = np.where(np.abs(h1p - h2p) <= 180, hsum / 2, np.where(hsum < 360, (hsum + 360) / 2, (hsum - 360) / 2))
    hp = np.where(c1p * c2p == 0, hsum, hp)
    t = (1 - 0.17 * np.cos(np.radians(hp - 30)) + 0.24 * np.cos(np.radians(2 * hp))
         + 0.32 * np.cos(np.radians(3 * hp + 6)) - 0.20 * np.cos(np.radians(4 * hp - 63)))
    d_theta = 30 * np.exp(-(((hp - 275) / 25) ** 2))
    rc = 2 * np.sqrt(Cp ** 7 / (Cp ** 7 + 25.0 ** 7))
    sl = 1 + 0.015 * (Lp - 50) ** 2 / np.sqrt(20 + (Lp - 50) ** 2)
    sc = 1 + 0.045 * Cp
    sh = 1 + 0.015 * Cp * t
    rt = -np.sin(np.radians(2 * d_theta)) * rc
    return np.sqrt((dLp / (kl * sl)) ** 2 + (dCp / (kc * sc)) ** 2 + (dHp / (kh * sh)) ** 2
                   + rt * (dCp / (kc * sc)) * (dHp / (kh * sh)))


def reference_white(reference_rgb):
    """The luminance Lab is taken relative to: the reference's brightest (99.5th percentile)."""
    xyz_ref = np.asarray(reference_rgb, float)[..., :3] @ XYZ_FROM_LINEAR_SRGB.T
    return max(float(np.percentile(xyz_ref[..., 1], 99.5)), 1e-6)


def image_delta_e(test_rgb, reference_rgb, mask=None, white=None):
    """Mean, 95th percentile and max CIEDE2000 between two linear-sRGB images, Lab relative to
    the reference's brightest luminance (so the comparison does not depend on exposure), or to
    `white` (images of a region only: the whole frame's white)."""
    white = reference_white(reference_rgb) if white is None else white
    de = delta_e2000(lab_from_linear_srgb(test_rgb, white), lab_from_linear_srgb(reference_rgb, white))
    if mask is not None:
        de = de[mask]
    if de.size == 0:
        return {"mean": 0.0, "p95": 0.0, "max": 0.0, "pixels": 0}
    return {"mean": float(de.mean()), "p95": float(np.percentile(de, 95)), "max": float(de.max()), "pixels": int(de.size)}
