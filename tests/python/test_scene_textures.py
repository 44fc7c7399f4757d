"""The textured scenes' procedural images and UVs (blend_scenes/sky_model.py, textures.py,
plants.blade_uvs), outside Blender: the HDR's direction convention against what Blender 3.4's
Cycles shows, its sun's energy, Preetham's sky, the leaf's cut-outs and normal map."""
import pathlib
import sys

import numpy as np
import pytest

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[2] / "blend_scenes"))
import garden  # noqa: E402
import plants  # noqa: E402
import sky_model  # noqa: E402
import textures  # noqa: E402

WIDTH, HEIGHT = 512, 256


@pytest.fixture(scope="module")
def sky():
    return sky_model.Sky()


@pytest.fixture(scope="module")
def image(sky):
    return sky_model.equirectangular(sky, WIDTH)


def test_directions_follow_blenders_environment_texture():
    """Measured with Blender 3.4's Cycles (a camera looking along each axis at an Environment
    Texture whose pixels hold their own u, v): +X at u = 0.5, +Y at u = 0.25, -X on the seam,
    +Z at the top row."""
    for direction, (u, v) in (((1, 0, 0), (0.5, 0.5)), ((0, 1, 0), (0.25, 0.5)), ((0, -1, 0), (0.75, 0.5)),
                              ((0, 0, 1), (0.5, 1.0)), ((0, 0, -1), (0.5, 0.0))):
        got = sky_model.uv_from_direction(np.array(direction, float))
        assert np.allclose(got, (u, v), atol=1e-12), (direction, got)
    rng = np.random.default_rng(1)
    u, v = rng.uniform(0.0, 1.0, (2, 1000))
    d = sky_model.direction_from_uv(u, v)
    assert np.allclose(np.linalg.norm(d, axis=-1), 1.0)
    assert np.allclose(sky_model.uv_from_direction(d), (u, v), atol=1e-9)


def test_pixel_solid_angles_cover_the_sphere():
    assert sky_model.pixel_solid_angles(WIDTH, HEIGHT).sum() * WIDTH == pytest.approx(4.0 * np.pi, rel=1e-12)


def test_the_sun_disc_is_where_the_sun_is_and_brings_its_irradiance(sky, image):
    sun = np.array(sky.sun_direction) / np.linalg.norm(sky.sun_direction)
    luminance = image @ sky_model._LUMINANCE
    row, column = np.unravel_index(np.argmax(luminance), luminance.shape)
    brightest = sky_model.direction_from_uv((column + 0.5) / WIDTH, (row + 0.5) / HEIGHT)
    assert np.degrees(np.arccos(brightest @ sun)) < 360.0 / WIDTH       # within a pixel
    disc = sky_model.sun_disc(sky, WIDTH, HEIGHT)
    solid = sky_model.pixel_solid_angles(WIDTH, HEIGHT)
    assert float(((disc @ sky_model._LUMINANCE) * solid).sum()) == pytest.approx(sky.sun_irradiance, rel=1e-9)
    # Irradiance on a plane facing the sun: the disc's, plus the sky's half of the sphere.
    d = sky_model.directions(WIDTH, HEIGHT)
    facing = ((disc @ sky_model._LUMINANCE) * np.maximum(d @ sun, 0.0) * solid).sum()
    assert facing == pytest.approx(sky.sun_irradiance * np.cos(np.radians(sky.sun_angle_deg / 4)), rel=1e-3)
    # Its radiance: at the centre irradiance / (solid angle x mean limb darkening 1 - 0.6 / 3),
    # spread over the pixels it covers (energy kept, so no pixel brighter than the centre), and
    # reached where the pixels are small against the disc.
    omega = 2.0 * np.pi * (1.0 - np.cos(np.radians(sky.sun_angle_deg / 2)))
    centre = sky.sun_irradiance / (omega * (1.0 - sky_model.LIMB_DARKENING / 3.0))
    assert luminance.max() <= centre
    fine = sky_model.sun_disc(sky, 2048, 1024) @ sky_model._LUMINANCE
    assert 0.8 * centre < fine.max() <= centre


def test_the_sky_is_brighter_towards_the_sun_and_blue_at_the_zenith(sky, image):
    disc = sky_model.sun_disc(sky, WIDTH, HEIGHT)
    sky_only = image - disc
    sun = np.array(sky.sun_direction) / np.linalg.norm(sky.sun_direction)
    near = sun + 0.15 * np.array([0.0, 0.0, 1.0]) - 0.1 * np.cross(sun, [0.0, 0.0, 1.0])
    far = np.array([-sun[0], -sun[1], sun[2]])             # the same height, opposite azimuth

    def at(direction):
        u, v = sky_model.uv_from_direction(direction)
        return sky_only[int(v * HEIGHT), int(u * WIDTH)]
    assert at(near) @ sky_model._LUMINANCE > 2.0 * (at(far) @ sky_model._LUMINANCE)
    zenith = sky_only[-1].mean(axis=0)
    assert zenith[2] > zenith[1] > zenith[0]
    # The mean radiance of the upper hemisphere is what the scene asked for.
    d = sky_model.directions(WIDTH, HEIGHT)
    solid = np.broadcast_to(sky_model.pixel_solid_angles(WIDTH, HEIGHT), d.shape[:2])
    above = d[..., 2] > np.sin(np.radians(1.0))
    mean = ((sky_only @ sky_model._LUMINANCE) * solid)[above].sum() / solid[above].sum()
    assert mean == pytest.approx(sky.sky_radiance, rel=0.03)
    assert np.isfinite(image).all() and image.min() >= 0.0 and image.dtype == np.float32


def test_preetham_zenith_chromaticity_is_a_daylight_white(sky):
    """Preetham's zenith (x, y) for turbidity 3, sun 58 degrees from the zenith, lies near the
    CIE daylight locus, bluer than D65 (x < 0.3127)."""
    xyY = sky_model.sky_xyY(sky, np.array([[0.0, 0.0, 1.0]]))
    x, y = float(xyY["x"][0]), float(xyY["y"][0])
    assert 0.24 < x < 0.3127 and 0.25 < y < 0.34


def test_the_sun_reddens_towards_the_horizon():
    high, low = (sky_model.sun_tint(sky_model.Sky(sun_direction=d)) for d in ((0.0, -0.3, 1.0), (0.0, -1.0, 0.08)))
    assert high @ sky_model._LUMINANCE == pytest.approx(1.0) and low @ sky_model._LUMINANCE == pytest.approx(1.0)
    assert low[0] / low[2] > 1.5 * high[0] / high[2] > 1.5


def test_the_leaf_is_cut_out_where_the_image_says_and_whole_where_the_insect_sits():
    albedo = textures.leaf_albedo()
    alpha = albedo[..., 3]
    width, height = textures.LEAF_SIZE
    assert albedo.shape == (height, width, 4) and 0.0 <= albedo.min() and albedo.max() <= 1.0
    assert alpha.min() == 0.0 and alpha.max() == 1.0
    # The holes: transparent pixels surrounded by leaf.
    for x, v, _, _ in textures.LEAF_HOLES:
        assert alpha[int(v * height), int((x + 1.0) / 2.0 * width)] == 0.0
    # Serration: along the margin the alpha comes and goes (26 teeth).
    margin = alpha[int(0.15 * height):int(0.85 * height), int(0.04 * width)]
    assert ((margin[1:] > 0.5) != (margin[:-1] > 0.5)).sum() >= 30
    # Where the figures' insect sits (the perch: along 0.46, on the midrib) the leaf is whole.
    assert (alpha[int(0.3 * height):int(0.62 * height), int(0.3 * width):int(0.7 * width)] == 1.0).all()
    assert 0.8 < alpha.mean() < 0.97


def test_the_leaf_normal_map_tilts_away_from_the_raised_midrib():
    encoded = textures.leaf_normal_map()
    normal = 2.0 * encoded.astype(np.float64) - 1.0
    assert np.allclose(np.linalg.norm(normal, axis=-1), 1.0, atol=1e-6) and normal[..., 2].min() > 0.5
    width, height = textures.LEAF_SIZE
    row = int(0.47 * height)
    middle = width // 2
    # A ridge along V at U = 0.5: right of it the surface falls to +U, so the normal leans to +U.
    assert normal[row, middle + 6, 0] > 0.05 and normal[row, middle - 7, 0] < -0.05
    # Between the veins, away from the midrib, the blade is nearly flat.
    assert np.abs(normal[row, int(0.25 * width), :2]).max() < 0.05


def test_blade_uvs_run_across_and_along_every_leaf():
    plant = garden.PLANTS["flowering"]()
    vertices, *_ = plant.polygons.arrays()
    uvs = plant.polygons.uvs()
    assert uvs.shape == (len(vertices), 2) and uvs.min() == 0.0 and uvs.max() == 1.0
    shape = plants.LeafShape(fold=0.0, cup=0.0, droop=0.0, twist=0.0, vein_depth=0.0, vein_slant=0.0, wave=0.0)
    grid, tip = plants.leaf_local(shape)
    grid_uv, base_uv, tip_uv = plants.blade_uvs(shape)
    assert grid_uv.shape[:2] == grid.shape[:2]
    # Flat, straight leaf: U grows with x (left margin 0, midrib 0.5), V with y (base 0, tip 1).
    assert np.all(np.diff(grid[..., 0], axis=1) > 0) and np.all(np.diff(grid_uv[..., 0], axis=1) > 0)
    assert np.all(np.diff(grid[..., 1], axis=0) > 0) and np.all(np.diff(grid_uv[..., 1], axis=0) > 0)
    assert np.allclose(grid_uv[:, shape.columns // 2, 0], 0.5) and np.allclose(grid[:, shape.columns // 2, 0], 0.0)
    assert np.allclose(grid_uv[..., 1] * shape.length, grid[..., 1])
    assert tuple(base_uv) == (0.5, 0.0) and tuple(tip_uv) == (0.5, 1.0) and tip[1] == pytest.approx(shape.length)
