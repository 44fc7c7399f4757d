"""The hybrid passes through a farm-style render, `-F OPEN_EXR_MULTILAYER`, read back with
oiiotool: Combined = RGB part + spectral part, the spectral mask, and the spectral EXR."""
import numpy as np
import pytest

import harness
from exr_channels import read_exr_channels, read_spectral_exr
from test_blender_command_line import make_blend, render_args

LAYER = "ViewLayer"


@pytest.fixture(scope="module")
def film_frame(tmp_path_factory):
    directory = tmp_path_factory.mktemp("passes")
    blend = make_blend(directory, "film", 48, 32)
    run = harness.run_blender(render_args(blend, directory / "frame_#", "OPEN_EXR_MULTILAYER"))
    run.assert_clean()
    assert run.returncode == 0, run.output[-3000:]
    return directory, run


def passes(channels, name, components="RGB"):
    return np.stack([channels[f"{LAYER}.{name}.{c}"] for c in components], axis=-1)


def test_multilayer_exr_holds_the_hybrid_passes(film_frame):
    directory, run = film_frame
    channels = read_exr_channels(directory / "frame_1.exr")
    combined = passes(channels, "Combined", "RGBA")
    rgb, spectral = passes(channels, "Morpho RGB Part"), passes(channels, "Morpho Spectral Part")
    mask = channels[f"{LAYER}.Morpho Spectral Mask.X"]
    assert np.allclose(combined[..., :3], rgb + spectral, atol=2e-5)
    assert mask.min() >= 0.0 and mask.max() <= 1.0
    film = mask > 0.5                                    # the thin-film ball
    assert 0.02 < film.mean() < 0.5
    assert spectral[film].max() > 0.01 and np.all(spectral[mask == 0.0] == 0.0)
    assert any("Mode hybrid | Spectral" in line for line in run.output.splitlines())


def test_spectral_exr_is_written_upright_next_to_the_blend(film_frame):
    directory, _ = film_frame
    frame = read_exr_channels(directory / "frame_1.exr")
    spectral = read_exr_channels(directory / "spectral_0001.exr")
    bands = [name for name in spectral if name.startswith("S0.")]
    assert len(bands) == 16                               # the default 16 sampled bins
    # Same picture, same orientation as Blender's frame (both files have row 0 at the top).
    for channel in "RGB":
        assert np.allclose(spectral[channel], frame[f"{LAYER}.Combined.{channel}"], atol=1e-5)


def test_spectral_exr_bands_integrate_to_the_spectral_part(tmp_path):
    """With the part-only layout (Spectral EXR Content: Spectral Part Only) the bands, ordered by
    the wavelengths their names give and integrated against the CMFs bin by bin, are the XYZ of
    Blender's Morpho Spectral Part pass: measured 4.7e-8 of the peak; a 5 % scale of the bands is
    5e-2 off, their order reversed 0.32, the whole-pixel layout 0.10."""
    import sys
    sys.path.insert(0, str(harness.ROOT / "tests" / "python"))
    sys.path.insert(0, str(harness.BUILD_DIR / "python"))
    from spectral_reference import bin_centres, xyz_of_bands, xyz_of_rgb
    directory = tmp_path
    blend = make_blend(directory, "film_part_only", 48, 32)
    run = harness.run_blender(render_args(blend, directory / "frame_#", "OPEN_EXR_MULTILAYER"))
    run.assert_clean()
    assert run.returncode == 0, run.output[-3000:]
    wavelengths, bands, _ = read_spectral_exr(directory / "spectral_0001.exr")
    np.testing.assert_allclose(wavelengths, bin_centres(16), atol=1e-4)
    spectral_part = xyz_of_rgb(passes(read_exr_channels(directory / "frame_1.exr"), "Morpho Spectral Part"))
    assert spectral_part.max() > 0.01
    worst = float(np.max(np.abs(xyz_of_bands(bands) - spectral_part)) / spectral_part.max())
    assert worst < 1e-5, f"XYZ of the bands vs the spectral part: {worst:.2e} of the peak (tolerance 1e-5)"


def test_rgb_only_render_has_an_empty_spectral_part(tmp_path):
    blend = make_blend(tmp_path, "passes", 32, 24)
    run = harness.run_blender(render_args(blend, tmp_path / "frame_#", "OPEN_EXR_MULTILAYER"))
    run.assert_clean()
    channels = read_exr_channels(tmp_path / "frame_1.exr")
    assert np.array_equal(passes(channels, "Morpho RGB Part"), passes(channels, "Combined"))
    assert not passes(channels, "Morpho Spectral Part").any()
    assert not channels[f"{LAYER}.Morpho Spectral Mask.X"].any()


def test_hybrid_passes_are_off_by_default(tmp_path):
    blend = make_blend(tmp_path, "basic", 32, 24)
    run = harness.run_blender(render_args(blend, tmp_path / "frame_#", "OPEN_EXR_MULTILAYER"))
    run.assert_clean()
    channels = read_exr_channels(tmp_path / "frame_1.exr")
    assert f"{LAYER}.Combined.R" in channels
    assert not any("Morpho" in name for name in channels)


# --- Blender's passes beside the hybrid ones, the complete spectral EXR, bad input -----------

CIE_CSV = harness.ROOT / "core" / "data" / "cie1931_2deg_cmf.csv"


def bin_cmf_weights(wavelengths):
    """Per channel: the CIE 1931 CMFs integrated over its bin (trapezoid on the 1 nm table), from
    the CSV itself, not through the core."""
    rows = [line.split(",") for line in CIE_CSV.read_text().splitlines() if line and line[0].isdigit()]
    table = np.array([[float(v) for v in row[:4]] for row in rows])
    width = wavelengths[1] - wavelengths[0]
    weights = []
    for centre in wavelengths:
        grid = np.linspace(centre - width / 2, centre + width / 2, int(round(width)) * 8 + 1)
        values = np.stack([np.interp(grid, table[:, 0], table[:, k]) for k in (1, 2, 3)], -1)
        weights.append(np.trapz(values, grid, axis=0))
    return np.array(weights)  # (bands, 3)


def xyz_from_linear_srgb(rgb):
    m = np.array([[0.4124564, 0.3575761, 0.1804375], [0.2126729, 0.7151522, 0.0721750],
                  [0.0193339, 0.1191920, 0.9503041]])
    return rgb @ m.T


def spectral_bands(channels):
    names = sorted((n for n in channels if n.startswith("S0.")), key=lambda n: float(n[3:-2].replace(",", ".")))
    wavelengths = np.array([float(n[3:-2].replace(",", ".")) for n in names])
    return wavelengths, np.stack([channels[n] for n in names], -1)


def test_complete_spectral_exr_has_combineds_xyz(film_frame):
    directory, _ = film_frame
    frame = read_exr_channels(directory / "frame_1.exr")
    spectral = read_exr_channels(directory / "spectral_0001.exr")
    wavelengths, bands = spectral_bands(spectral)
    xyz_file = bands @ bin_cmf_weights(wavelengths)
    xyz_combined = xyz_from_linear_srgb(passes(frame, "Combined"))
    scale = np.abs(xyz_combined).max(-1)
    lit = scale > 0.0
    relative = np.abs(xyz_file - xyz_combined)[lit].max(-1) / scale[lit]
    assert lit.mean() > 0.9 and relative.max() < 1e-3, f"worst pixel {relative.max():.2e}"
    assert not bands[~lit].any()
    # Whole pixels: the RGB ground has a spectrum too, not only the film.
    mask = frame[f"{LAYER}.Morpho Spectral Mask.X"]
    assert bands[mask == 0.0].max() > 1e-3


def test_spectral_exr_carries_the_passes_and_blender_reads_them(film_frame, tmp_path):
    directory, _ = film_frame
    path = directory / "spectral_0001.exr"
    frame = read_exr_channels(directory / "frame_1.exr")
    spectral = read_exr_channels(path)
    for name, ids in (("Depth", "Z"), ("Normal", "XYZ"), ("IndexOB", "X"), ("CryptoObject00", "rgba")):
        for c in ids:
            assert np.array_equal(spectral[f"{name}.{c}"], frame[f"{LAYER}.{name}.{c}"]), f"{name}.{c}"
    assert "morphoSpectrumContent" in harness_info(path)
    results, _ = harness.run_script("read_exr_in_blender.py", tmp_path, path, 48, 32, "Combined", "Depth", "Normal")
    assert {"Combined", "Depth", "Normal", "CryptoObject00", "Mist"} <= set(results["outputs"])
    read = read_exr_channels(tmp_path / "read_0001.exr")
    assert np.allclose(read["Depth.V"], spectral["Depth.Z"], rtol=1e-6)
    assert np.allclose(read["Combined.G"], spectral["G"], atol=1e-6)


def harness_info(path):
    import subprocess
    return subprocess.run(["oiiotool", "--info", "-v", str(path)], capture_output=True, text=True, check=True).stdout


def test_every_pass_in_the_multilayer_exr_and_png_gets_combined(tmp_path):
    blend = make_blend(tmp_path, "all_passes", 32, 24)
    run = harness.run_blender(render_args(blend, tmp_path / "frame_#", "OPEN_EXR_MULTILAYER"))
    run.assert_clean()
    assert run.returncode == 0
    channels = read_exr_channels(tmp_path / "frame_1.exr")
    layers = {name.split(".")[1] for name in channels}
    assert layers == {"Combined", "Depth", "Mist", "Position", "Normal", "Vector", "UV", "IndexOB", "IndexMA",
                      "CryptoObject00", "CryptoObject01", "CryptoObject02", "CryptoMaterial00",
                      "CryptoMaterial01", "CryptoMaterial02", "CryptoAsset00", "CryptoAsset01", "CryptoAsset02"}
    # Index passes of objects left at index 0: the artist is told why they are black.
    assert "Object Index pass is 0 everywhere" in run.output and "Material Index pass is 0" in run.output
    png = harness.run_blender(render_args(blend, tmp_path / "still_#", "PNG"))
    png.assert_clean()
    assert png.returncode == 0 and (tmp_path / "still_1.png").stat().st_size > 0


def test_passes_on_a_scene_without_camera_fail_clearly(tmp_path):
    blend = make_blend(tmp_path, "no_camera_passes", 32, 24)
    run = harness.run_blender(render_args(blend, tmp_path / "frame_#", "OPEN_EXR_MULTILAYER"))
    run.assert_clean()
    assert run.returncode == 1 and "no camera" in run.output.lower()


def test_unwritable_spectral_exr_keeps_the_frame_and_its_passes(tmp_path):
    blend = make_blend(tmp_path, "unwritable_spectral", 32, 24)
    run = harness.run_blender(render_args(blend, tmp_path / "frame_#", "OPEN_EXR_MULTILAYER"))
    run.assert_clean()
    assert run.returncode == 0
    assert "spectral EXR ('spectral_exr'): cannot write '/proc/morpho_spectral_0001.exr'" in run.output
    channels = read_exr_channels(tmp_path / "frame_1.exr")
    assert channels[f"{LAYER}.Depth.Z"].min() < 100 and channels[f"{LAYER}.CryptoObject00.g"].max() == 1.0
