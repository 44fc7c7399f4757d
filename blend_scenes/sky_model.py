"""A procedural HDR environment: Preetham et al.'s clear-sky model plus a sun disc, as an
equirectangular float image in Blender's convention (no downloaded asset; no bpy here, so the
sky is tested outside Blender).

- Sky: A. J. Preetham, P. Shirley, B. Smits, "A Practical Analytic Model for Daylight"
  (SIGGRAPH 1999): Perez et al.'s luminance distribution
  F(theta, gamma) = (1 + A e^(B / cos theta)) (1 + C e^(D gamma) + E cos^2 gamma), fitted per
  turbidity T for Y and the chromaticities x, y (the paper's Appendix A.2), relative to the
  zenith values of its Eqs. (A.2)-(A.4). xyY -> XYZ -> linear Rec. 709 (Blender's scene linear).
  The sky is scaled so that its mean radiance over the upper hemisphere is `sky_radiance`.
- Ground: below the horizon a grey-brown ground of albedo `ground_albedo`, lit by the sun and
  the sky (Lambertian: albedo x horizontal irradiance / pi), faded into the horizon over 1 deg.
- Sun: a disc of angular diameter `sun_angle_deg` towards `sun_direction` with limb darkening
  I(mu) = 1 - 0.6 (1 - mu), tinted by the air mass it shines through (Rayleigh tau = 0.008735
  lambda^-4.08, Angstrom aerosols beta lambda^-1.3 with Preetham's beta(T) = 0.04608 T - 0.04586,
  Kasten's air mass), its pixels' coverage supersampled and the whole disc scaled so that its
  irradiance at normal incidence, summed over the image's pixels, is `sun_irradiance` (what a
  Blender sun lamp of that Strength gives).

Equirectangular directions (Cycles' direction_to_equirectangular, Blender's Environment Texture):
u = (pi - atan2(y, x)) / (2 pi), v = 1 - acos(z) / pi: +X at the image's centre, +Y at u = 1/4,
the seam at -X (measured in Blender 3.4's Cycles); rows from the bottom (row 0 is v ~ 0,
straight down), as Blender stores pixels.
"""

from dataclasses import dataclass

import numpy as np

# Preetham 1999, Appendix A.2: Perez coefficients (A..E) = slope * T + offset, for Y, x, y.
_PEREZ = {
    "Y": ((0.1787, -1.4630), (-0.3554, 0.4275), (-0.0227, 5.3251), (0.1206, -2.5771), (-0.0670, 0.3703)),
    "x": ((-0.0193, -0.2592), (-0.0665, 0.0008), (-0.0004, 0.2125), (-0.0641, -0.8989), (-0.0033, 0.0452)),
    "y": ((-0.0167, -0.2608), (-0.0950, 0.0092), (-0.0079, 0.2102), (-0.0441, -1.6537), (-0.0109, 0.0529)),
}
# Zenith chromaticity (Eq. A.3, A.4): [T^2, T, 1] M [theta_s^3, theta_s^2, theta_s, 1].
_ZENITH_X = np.array([[0.00166, -0.00375, 0.00209, 0.0], [-0.02903, 0.06377, -0.03202, 0.00394],
                      [0.11693, -0.21196, 0.06052, 0.25886]])
_ZENITH_Y = np.array([[0.00275, -0.00610, 0.00317, 0.0], [-0.04214, 0.08970, -0.04153, 0.00516],
                      [0.15346, -0.26756, 0.06670, 0.26688]])
# XYZ -> linear Rec. 709 / sRGB primaries, D65 white (IEC 61966-2-1).
_RGB_FROM_XYZ = np.array([[3.2404542, -1.5371385, -0.4985314], [-0.9692660, 1.8760108, 0.0415560],
                          [0.0556434, -0.2040259, 1.0572252]])
_LUMINANCE = np.array([0.2126, 0.7152, 0.0722])      # Rec. 709 Y of linear RGB
_SUN_WAVELENGTHS_UM = np.array([0.610, 0.550, 0.465])  # where R, G, B are centred
LIMB_DARKENING = 0.6


@dataclass
class Sky:
    sun_direction: tuple = (-0.3, -0.5, 1.0)    # towards the sun (normalised on use)
    turbidity: float = 3.0                      # 2: very clear, 6: hazy
    sky_radiance: float = 0.55                  # mean radiance of the upper hemisphere
    sun_irradiance: float = 3.5                 # W/m^2 at normal incidence (a sun lamp's Strength)
    sun_angle_deg: float = 0.53                 # angular diameter
    ground_albedo: tuple = (0.16, 0.14, 0.10)


def directions(width, height):
    """(height, width, 3) unit directions of the pixel centres, rows from the bottom."""
    v, u = np.meshgrid((np.arange(height) + 0.5) / height, (np.arange(width) + 0.5) / width,
                       indexing="ij")
    return direction_from_uv(u, v)


def direction_from_uv(u, v):
    phi, latitude = np.pi - 2.0 * np.pi * u, np.pi * v - 0.5 * np.pi
    return np.stack([np.cos(latitude) * np.cos(phi), np.cos(latitude) * np.sin(phi),
                     np.sin(latitude)], axis=-1)


def uv_from_direction(d):
    d = np.asarray(d, dtype=np.float64)
    d = d / np.linalg.norm(d, axis=-1, keepdims=True)
    return ((np.pi - np.arctan2(d[..., 1], d[..., 0])) / (2.0 * np.pi),
            1.0 - np.arccos(np.clip(d[..., 2], -1.0, 1.0)) / np.pi)


def pixel_solid_angles(width, height):
    """(height, 1) solid angle of each row's pixels (they sum to 4 pi over the image)."""
    band = np.sin(np.pi * (np.arange(1, height + 1) / height) - 0.5 * np.pi) - np.sin(
        np.pi * (np.arange(height) / height) - 0.5 * np.pi)
    return (2.0 * np.pi / width * band)[:, None]


def _perez(coefficients, turbidity, cos_theta, gamma):
    a, b, c, d, e = (slope * turbidity + offset for slope, offset in coefficients)
    return (1.0 + a * np.exp(b / cos_theta)) * (1.0 + c * np.exp(d * gamma) + e * np.cos(gamma) ** 2)


def sky_xyY(sky, d):
    """Preetham's sky (relative luminance Y, chromaticity x, y) towards unit directions `d`
    (z up), for directions above the horizon."""
    sun = np.asarray(sky.sun_direction, dtype=np.float64)
    sun = sun / np.linalg.norm(sun)
    theta_s = np.arccos(np.clip(sun[2], -1.0, 1.0))
    t = sky.turbidity
    cos_theta = np.maximum(d[..., 2], 0.01)          # Perez' fit diverges at the horizon
    gamma = np.arccos(np.clip(d @ sun, -1.0, 1.0))
    chi = (4.0 / 9.0 - t / 120.0) * (np.pi - 2.0 * theta_s)
    zenith_y = (4.0453 * t - 4.9710) * np.tan(chi) - 0.2155 * t + 2.4192
    powers_t, powers_s = np.array([t * t, t, 1.0]), np.array([theta_s ** 3, theta_s ** 2, theta_s, 1.0])
    zenith = {"Y": zenith_y, "x": powers_t @ _ZENITH_X @ powers_s, "y": powers_t @ _ZENITH_Y @ powers_s}
    return {k: zenith[k] * _perez(_PEREZ[k], t, cos_theta, gamma)
            / _perez(_PEREZ[k], t, np.array(1.0), np.array(theta_s)) for k in ("Y", "x", "y")}


def rgb_from_xyY(Y, x, y):
    y = np.maximum(y, 1e-6)
    xyz = np.stack([x * Y / y, Y, (1.0 - x - y) * Y / y], axis=-1)
    return xyz @ _RGB_FROM_XYZ.T


def sun_tint(sky):
    """Linear RGB transmittance of the atmosphere towards the sun, normalised to luminance 1."""
    sun = np.asarray(sky.sun_direction, dtype=np.float64)
    elevation = np.degrees(np.arcsin(sun[2] / np.linalg.norm(sun)))
    zenith_deg = 90.0 - elevation
    air_mass = 1.0 / (np.cos(np.radians(zenith_deg)) + 0.15 * (93.885 - zenith_deg) ** -1.253)
    beta = 0.04608 * sky.turbidity - 0.04586
    tau = 0.008735 * _SUN_WAVELENGTHS_UM ** -4.08 + beta * _SUN_WAVELENGTHS_UM ** -1.3
    transmittance = np.exp(-tau * air_mass)
    return transmittance / float(transmittance @ _LUMINANCE)


def sun_disc(sky, width, height, supersample=8):
    """(height, width, 3) radiance of the sun disc alone; its irradiance over the image is
    sky.sun_irradiance x sun_tint (luminance sky.sun_irradiance)."""
    sun = np.asarray(sky.sun_direction, dtype=np.float64)
    sun = sun / np.linalg.norm(sun)
    radius = np.radians(0.5 * sky.sun_angle_deg)
    image = np.zeros((height, width))
    # The pixels the disc can touch: centres within the radius + 2 pixel diagonals of its own
    # (a pixel is at most 2 pi / width by pi / height).
    reach = radius + 2.0 * (2.0 * np.pi / width + np.pi / height)
    rows, columns = np.nonzero(directions(width, height) @ sun > np.cos(min(reach, np.pi)))
    offsets = (np.arange(supersample) + 0.5) / supersample - 0.5
    du, dv = np.meshgrid(offsets, offsets, indexing="ij")
    u = (columns[:, None] + 0.5 + du.ravel()[None]) / width
    v = (rows[:, None] + 0.5 + dv.ravel()[None]) / height
    d = direction_from_uv(u, v)
    cos_angle = d @ sun
    inside = cos_angle > np.cos(radius)
    # Limb darkening: mu = cos of the angle at the sun's surface, sqrt(1 - (angle / radius)^2).
    angle = np.arccos(np.clip(cos_angle, -1.0, 1.0))
    mu = np.sqrt(np.clip(1.0 - (angle / radius) ** 2, 0.0, 1.0))
    # Subsamples weighted by their solid angle (cos latitude) within the pixel.
    weight = np.cos(np.pi * v - 0.5 * np.pi)
    profile = np.where(inside, 1.0 - LIMB_DARKENING * (1.0 - mu), 0.0)
    image[rows, columns] = (profile * weight).sum(axis=1) / np.maximum(weight.sum(axis=1), 1e-12)
    irradiance = float((image * pixel_solid_angles(width, height)).sum())
    if irradiance <= 0.0:
        raise ValueError("the sun disc covers no pixel")
    return image[..., None] * (sky.sun_irradiance / irradiance) * sun_tint(sky)


def equirectangular(sky, width=1024, height=None):
    """(height, width, 3) float32 linear RGB radiance: sky, ground and sun; rows from the
    bottom (Blender's pixel order)."""
    height = height or width // 2
    d = directions(width, height)
    xyY = sky_xyY(sky, d)
    rgb = np.maximum(rgb_from_xyY(xyY["Y"], xyY["x"], xyY["y"]), 0.0)
    above = d[..., 2] > 0.0
    solid = np.broadcast_to(pixel_solid_angles(width, height), above.shape)
    luminance = rgb @ _LUMINANCE
    rgb *= sky.sky_radiance / ((luminance * solid)[above].sum() / solid[above].sum())
    sun = sun_disc(sky, width, height)
    # The ground: Lambertian under the sun and the sky (their irradiance on a horizontal plane).
    sun_dir = np.asarray(sky.sun_direction, dtype=np.float64) / np.linalg.norm(sky.sun_direction)
    horizontal = ((rgb * (np.maximum(d[..., 2], 0.0) * solid)[..., None])[above].sum(axis=0)
                  + (sun * solid[..., None]).sum(axis=(0, 1)) * max(sun_dir[2], 0.0))
    ground = np.asarray(sky.ground_albedo) * horizontal / np.pi
    fade = np.clip(d[..., 2] / np.sin(np.radians(1.0)) * 0.5 + 0.5, 0.0, 1.0)[..., None]
    horizon = rgb * fade + ground * (1.0 - fade)
    return (horizon + sun).astype(np.float32)
