"""Node parity with Cycles (issue 11): every supported node, rendered as Emission on a tile seen
by an orthographic camera (scripts/node_parity_cases.py), matches Cycles per pixel within 1e-3
(relative above 1); the world's node tree seen by the camera (Environment Texture, Gradient,
Mix, Background strength) likewise. Both renders come from the same Blender run.

A failing case names its tile, its largest error and writes node_parity_compare.png (Cycles |
Morpho | 4 x |difference|) next to the renders.
"""
import numpy as np
import pytest

import harness
import parity_checks

TOLERANCE = 1e-3
# Cases whose value is one constant over the tile (the others must vary, or they test little).
CONSTANT_CASES = {"value", "clamp_minmax", "geometry_backfacing", "geometry_backfacing_flipped", "fresnel_flipped"}


@pytest.fixture(scope="module")
def parity(tmp_path_factory):
    out = tmp_path_factory.mktemp("node_parity")
    results, run = harness.run_script("node_parity_cases.py", out)
    assert not results["errors"], f"renders failed: {results['errors']}"
    return out, results, run


def pixel_errors(reference, test):
    """Per pixel: the largest channel error, relative where |reference| > 1."""
    error = np.abs(test[..., :3] - reference[..., :3]) / np.maximum(1.0, np.abs(reference[..., :3]))
    return error.max(axis=-1)


def case_errors(cycles, morpho, tiles):
    return {name: float(pixel_errors(cycles[y:y + h, x:x + w], morpho[y:y + h, x:x + w]).max())
            for name, (x, y, w, h) in tiles.items()}


def test_every_node_matches_cycles_per_pixel(parity):
    out, results, _ = parity
    cycles, morpho = np.load(out / "cycles.npy"), np.load(out / "morpho.npy")
    assert np.isfinite(morpho).all()
    errors = case_errors(cycles, morpho, results["tiles"])
    failures = {name: round(e, 6) for name, e in errors.items() if not e <= TOLERANCE}
    if failures:
        image = parity_checks.write_comparison(out, "node_parity", cycles, morpho)
        pytest.fail(f"{len(failures)} of {len(errors)} node cases differ from Cycles by more than "
                    f"{TOLERANCE} (case: max error): {failures}; see {image}")
    assert len(errors) >= 200


def test_cases_are_not_trivial(parity):
    """Each case's tile shows the node (varies over the tile) and Cycles renders no NaN."""
    out, results, _ = parity
    cycles = np.load(out / "cycles.npy")
    assert np.isfinite(cycles).all()
    flat = [name for name, (x, y, w, h) in results["tiles"].items()
            if name not in CONSTANT_CASES and cycles[y:y + h, x:x + w, :3].std() < 1e-3]
    assert not flat, f"cases with a constant value (they test nothing): {flat}"


def test_world_node_tree_matches_cycles_per_pixel(parity):
    out, results, _ = parity
    assert not results["world_errors"], results["world_errors"]
    cycles, morpho = np.load(out / "world_cycles.npy"), np.load(out / "world_morpho.npy")
    assert cycles[..., :3].std() > 0.1, "the world shows no texture"
    error = pixel_errors(cycles, morpho).max()
    if not error <= TOLERANCE:
        image = parity_checks.write_comparison(out, "world_parity", cycles, morpho)
        pytest.fail(f"world: max error {error:.2e} > {TOLERANCE}; see {image}")


def test_the_only_warning_is_the_missing_image(parity):
    """Missing file: Cycles' magenta and one warning naming the image, the render goes on."""
    out, results, run = parity
    warnings = [line for line in run.output.splitlines() if line.startswith("Warning: Morpho")]
    scene_warnings = [w for w in warnings if "no visible mesh" not in w]  # the world-only scene
    assert len(scene_warnings) == 1 and "'ParityMissing'" in scene_warnings[0], warnings
    x, y, w, h = results["tiles"]["image_missing"]
    morpho = np.load(out / "morpho.npy")[y:y + h, x:x + w, :3]
    assert np.allclose(morpho, [1.0, 0.0, 1.0])


def test_the_check_sees_a_2e3_error(parity):
    out, results, _ = parity
    cycles = np.load(out / "cycles.npy")
    x, y, w, h = results["tiles"]["noise_3d"]
    shifted = cycles.copy()
    shifted[y + 3, x + 5, 1] += 2e-3
    errors = case_errors(cycles, shifted, results["tiles"])
    assert errors["noise_3d"] > TOLERANCE and max(v for k, v in errors.items() if k != "noise_3d") == 0.0
