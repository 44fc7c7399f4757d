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


def test_spectral_exr_bands_integrate_to_the_spectral_part(film_frame):
    """The bands, ordered by the wavelengths their names give and integrated against the CMFs
    bin by bin, are the XYZ of Blender's Morpho Spectral Part pass: measured 4.7e-8 of the peak;
    a 5 % scale of the bands is 5e-2 off, their order reversed 0.32."""
    import sys
    sys.path.insert(0, str(harness.ROOT / "tests" / "python"))
    sys.path.insert(0, str(harness.BUILD_DIR / "python"))
    from spectral_reference import bin_centres, xyz_of_bands, xyz_of_rgb
    directory, _ = film_frame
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
