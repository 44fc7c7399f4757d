"""Blender's data and Cryptomatte passes, Morpho against Cycles on the same scene, rendered by
the same Blender (scripts/passes_cases.py) and read back with oiiotool:

- every data pass (Depth, Mist, Position, Normal, UV, IndexOB, IndexMA, Vector) equals Cycles'
  per pixel within 1e-4 (Depth: relative), one sample through the same point of each pixel;
- the mattes Blender's own Cryptomatte node decodes from Morpho's Crypto passes (objects,
  materials, assets selected by name) overlap Cycles' with IoU >= 0.99;
- Vector (motion pass) equals Cycles' per pixel within 1e-3 pixels with objects and the camera
  moving between frames 0, 1 and 2, and with motion blur on as Cycles writes it;
- the multilayer EXR has Cycles' channels and Cryptomatte metadata, and the manifests' hashes are
  Cycles' own.
"""
import functools
import json
import sys

import numpy as np
import pytest

import harness
from exr_channels import read_exr_channels as read_uncached

sys.path.insert(0, str(harness.BUILD_DIR / "python"))
morpho_core = pytest.importorskip("morpho_core")

LAYER = "ViewLayer"
DATA_PASSES = [("Depth", "Z"), ("Mist", "Z"), ("Position", "XYZ"), ("Normal", "XYZ"), ("UV", "UVA"),
               ("IndexOB", "X"), ("IndexMA", "X"), ("Vector", "XYZW")]
TOLERANCE = 1e-4
MATTES = ["object_Cube", "object_Sphere", "object_Moon", "object_Ground", "material_Blue",
          "material_Orange", "asset_Sphere", "asset_Cube"]
IOU_FLOOR = 0.99


@functools.lru_cache(maxsize=None)
def read_exr_channels(path):  # oiiotool's text dump is slow: read each file once
    return read_uncached(path)


@pytest.fixture(scope="module")
def cases(tmp_path_factory):
    out = tmp_path_factory.mktemp("data_passes")
    results, _ = harness.run_script("passes_cases.py", out)
    assert not any(results.values()), f"a render failed: {results}"
    return out


@pytest.fixture(scope="module")
def data(cases):
    return read_exr_channels(cases / "data_cycles.exr"), read_exr_channels(cases / "data_morpho.exr")


def layer_pass(channels, name, ids):
    return np.stack([channels[f"{LAYER}.{name}.{c}"] for c in ids], axis=-1)


def pass_errors(cycles, morpho, name):
    """Per pixel: how far Morpho is from Cycles, in units of the allowed error."""
    allowed = TOLERANCE * np.maximum(1.0, np.abs(cycles)) if name == "Depth" else TOLERANCE
    return (np.abs(morpho - cycles) / allowed).max(axis=-1)


@pytest.mark.parametrize("name,ids", DATA_PASSES, ids=[p for p, _ in DATA_PASSES])
def test_data_pass_equals_cycles_per_pixel(data, name, ids):
    cycles, morpho = (layer_pass(c, name, ids) for c in data)
    errors = pass_errors(cycles, morpho, name)
    bad = np.argwhere(errors > 1.0)
    assert not len(bad), (f"{name}: {len(bad)} pixels beyond {TOLERANCE} of Cycles, first (row, col): "
                          f"{bad[:5].tolist()}, Cycles {cycles[tuple(bad[0])]}, Morpho {morpho[tuple(bad[0])]}")
    if name == "Vector":
        assert np.abs(cycles).max() < TOLERANCE  # a still scene: no motion in either
    else:
        assert np.ptp(cycles.reshape(-1, len(ids)), axis=0).max() > 0.5, f"{name} is flat: the case tests nothing"


VECTOR_TOLERANCE = 1e-3  # pixels


@pytest.mark.parametrize("case", ["vector", "vector_blur"])
def test_vector_pass_equals_cycles_with_objects_and_the_camera_moving(cases, case):
    cycles, morpho = (layer_pass(read_exr_channels(cases / f"{case}_{engine}.exr"), "Vector", "XYZW")
                      for engine in ("cycles", "morpho"))
    if case == "vector":
        # The case moves things by pixels, differently towards the previous and the next frame.
        assert np.abs(cycles).max() > 1.0 and np.abs(cycles[..., :2] - cycles[..., 2:]).max() > 0.5
    errors = np.abs(morpho - cycles).max(axis=-1)
    bad = np.argwhere(errors > VECTOR_TOLERANCE)
    assert not len(bad), (f"{case}: {len(bad)} pixels beyond {VECTOR_TOLERANCE} px of Cycles, first (row, col): "
                          f"{bad[:5].tolist()}, Cycles {cycles[tuple(bad[0])]}, Morpho {morpho[tuple(bad[0])]}")


def test_the_check_sees_a_one_pixel_shift_and_a_swapped_index(data):
    cycles, morpho = (layer_pass(c, "Depth", "Z") for c in data)
    assert (pass_errors(cycles, np.roll(morpho, 1, axis=1), "Depth") > 1.0).sum() > 100
    index = layer_pass(data[1], "IndexOB", "X")
    assert (pass_errors(layer_pass(data[0], "IndexOB", "X"), np.where(index == 5, 7, index), "IndexOB") > 1).any()


def test_scene_has_background_back_faces_and_the_emitter(data):
    cycles, _ = data
    depth = layer_pass(cycles, "Depth", "Z")[..., 0]
    assert (depth == 1e10).sum() > 20                       # background
    assert 9.0 in np.unique(layer_pass(cycles, "IndexOB", "X"))  # the emission-only plane


def iou(a, b):
    union = np.count_nonzero(a | b)
    return np.count_nonzero(a & b) / union if union else 1.0


@pytest.mark.parametrize("matte", MATTES)
def test_cryptomatte_node_decodes_the_same_mattes_as_cycles(cases, matte):
    cycles = read_exr_channels(cases / "mattes_cycles_0001.exr")[f"{matte}.V"]
    morpho = read_exr_channels(cases / "mattes_morpho_0001.exr")[f"{matte}.V"]
    assert (cycles > 0.5).sum() > 150, f"{matte}: Cycles' matte is nearly empty: the case tests nothing"
    hard = iou(cycles > 0.5, morpho > 0.5)
    soft = np.minimum(cycles, morpho).sum() / np.maximum(cycles, morpho).sum()
    assert hard >= IOU_FLOOR and soft >= IOU_FLOOR, f"{matte}: IoU {hard:.4f} (soft {soft:.4f}) < {IOU_FLOOR}"


def test_multilayer_exr_has_cycles_channels(data):
    cycles, morpho = data
    assert sorted(cycles) == sorted(morpho)
    assert f"{LAYER}.CryptoAsset02.a" in morpho           # 6 levels: three passes of two ranks


def exr_metadata(path):
    import subprocess
    info = subprocess.run(["oiiotool", "--info", "-v", str(path)], capture_output=True, text=True, check=True).stdout
    fields = {}
    for line in info.splitlines():
        key, _, value = line.strip().partition(": ")
        if key.startswith("cryptomatte/"):
            fields[key] = value.strip('"')
    return fields


def test_cryptomatte_metadata_is_cycles_and_the_hashes_are_cycles_own(cases):
    cycles, morpho = exr_metadata(cases / "frame_cycles.exr"), exr_metadata(cases / "frame_morpho.exr")
    assert sorted(cycles) == sorted(morpho) and len(morpho) == 12   # 3 layers x name/hash/conversion/manifest
    for key, value in morpho.items():
        if not key.endswith("/manifest"):
            assert value == cycles[key]
            continue
        # Each name Cycles listed hashes, with Morpho's MurmurHash3, to Cycles' value.
        for name, digest in json.loads(cycles[key]).items():
            assert morpho_core.cryptomatte_hash(name) == int(digest, 16), name
        manifest = json.loads(value)
        assert manifest and all(morpho_core.cryptomatte_hash(n) == int(h, 16) for n, h in manifest.items())
    prefix = morpho_core.cryptomatte_metadata_prefix(f"{LAYER}.CryptoObject")
    assert morpho[prefix + "name"] == f"{LAYER}.CryptoObject"
    objects = {name.split(".")[0] for name in json.loads(morpho[prefix + "manifest"])}
    assert objects == {"Cube", "Sphere", "Moon", "Ground", "Wall", "Glow"}
