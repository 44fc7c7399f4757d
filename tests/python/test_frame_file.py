"""A frame's export as a file (export/frame_file.py), what the farm's tiles render from: every
value comes back as it was (types, dtypes, bits), a tile rendered from the file equals the same
region rendered from the export itself, and a file of another version, kind or a damaged one
is refused with a message."""
import json
import pathlib
import sys

import numpy as np
import pytest

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[2] / "python_addon"))
from morpho.engine.builder import build_scene  # noqa: E402
from morpho.export import frame_file  # noqa: E402
from morpho.export.scene_data import InstanceData, MeshData, SceneData, field, record  # noqa: E402

from test_export_builder import needs_scene, simple_scene_data  # noqa: E402


def same(a, b, where="value"):
    """Deep equality that also checks types, array dtypes and shapes, and float bits."""
    assert type(a) is type(b), (where, type(a), type(b))
    if isinstance(a, np.ndarray):
        assert a.dtype == b.dtype and a.shape == b.shape, where
        assert a.tobytes() == b.tobytes(), where
    elif isinstance(a, dict):
        assert list(a) == list(b), where
        for key in a:
            same(a[key], b[key], f"{where}[{key!r}]")
    elif isinstance(a, (list, tuple)):
        assert len(a) == len(b), where
        for i, (x, y) in enumerate(zip(a, b)):
            same(x, y, f"{where}[{i}]")
    elif hasattr(a, "__record_fields__"):
        for name in a.__record_fields__:
            same(getattr(a, name), getattr(b, name), f"{where}.{name}")
    elif isinstance(a, float) and a != a:
        assert b != b, where
    else:
        assert a == b, where


def rich_scene():
    data = simple_scene_data(24, 16)
    mesh = data.meshes["quad#0"]
    mesh.corner_uvs = np.random.default_rng(1).random((6, 2), dtype=np.float32)
    mesh.material_indices = np.array([0, 1], np.uint32)
    mesh.attributes = {"Col": np.linspace(0, 1, 18, dtype=np.float32).reshape(6, 3)}
    data.instances[0].motion = np.stack([np.eye(4), np.eye(4) * 1.5])
    data.materials["Tex"] = {"name": "Tex", "elements": [{"type": "diffuse", "color": (0.1, 0.2, 1 / 3)}],
                             "images": [{"name": "px", "pixels": np.arange(24, dtype=np.uint8).reshape(2, 4, 3)}],
                             "table": {1: "one", (2, 3): [np.float32(0.1), 1e-300, float("inf"), float("nan")]}}
    data.warnings = ["a warning"]
    return data


def test_every_value_comes_back_as_it_was(tmp_path):
    data = rich_scene()
    settings = dict(data.settings, spectral={"representation": "auto", "range": (380.0, 780.0)})
    info = {"layer": "ViewLayer", "passes": [["Combined", "RGBA", "COLOR"]], "use_pass_hybrid": True}
    path = tmp_path / "layer_0.export"
    frame_file.dump_frame_export(path, data, settings, info)
    loaded, loaded_settings, loaded_info = frame_file.load_frame_export(path)
    assert isinstance(loaded, SceneData) and isinstance(loaded.meshes["quad#0"], MeshData)
    assert isinstance(loaded.instances[0], InstanceData)
    # numpy scalars come back as Python numbers of the same value (float32 -> float64 exactly)
    table = data.materials["Tex"]["table"]
    table[(2, 3)][0] = float(table[(2, 3)][0])
    same(data, loaded, "scene")
    same(settings, loaded_settings, "settings")
    same(info, loaded_info, "info")
    plain, arrays = frame_file.read_container(path)     # plain arrays only: no pickle, no objects
    assert plain["format"] == frame_file.FORMAT and arrays and not any(a.dtype.hasobject for a in arrays.values())


@needs_scene
def test_a_tile_rendered_from_the_file_equals_the_same_region_of_the_export(tmp_path):
    import morpho_core

    data = simple_scene_data(24, 16)
    data.settings.update(samples=3, seed=7, rows_bottom_up=True)    # Blender's row order, as the farm renders
    # The two quads of simple_scene_data are coplanar: which one a ray hits depends on the BVH's
    # traversal order (z-fighting), not on the samples. Half the second one, beside the first.
    data.instances[1].matrix = np.diag([0.5, 0.5, 1.0, 1.0])
    data.instances[1].matrix[:3, 3] = [1.2, 0.3, 0.2]
    path = tmp_path / "layer_0.export"
    frame_file.dump_frame_export(path, data, data.settings)
    loaded, settings, _ = frame_file.load_frame_export(path)
    region = [5, 3, 17, 11]
    direct = build_scene(morpho_core, data).render(dict(data.settings, region=region))
    tile = build_scene(morpho_core, loaded).render(dict(settings, region=region))
    whole = build_scene(morpho_core, data).render(data.settings)["combined"]
    assert tile["combined"].shape[:2] == (8, 12)
    assert np.array_equal(tile["combined"], direct["combined"])
    rows = slice(16 - 11, 16 - 3)      # the region counts rows from the top, the image from the bottom
    assert np.max(np.abs(tile["combined"] - whole[rows, 5:17])) <= 1e-5
    assert np.any(tile["combined"][..., :3] > 0)


def test_other_versions_kinds_and_damaged_files_are_refused(tmp_path):
    data = simple_scene_data()
    path = tmp_path / "export.export"
    frame_file.dump_frame_export(path, data, data.settings)

    def rewritten(change):
        plain, arrays = frame_file.read_container(path)
        arrays = {key: np.array(array) for key, array in arrays.items()}
        change(plain, arrays)
        target = tmp_path / f"changed{len(list(tmp_path.iterdir()))}.export"
        frame_file.write_container(target, plain, arrays)
        return target

    with pytest.raises(frame_file.FrameFileError, match="version 99 of the frame export"):
        frame_file.load_frame_export(rewritten(lambda plain, _: plain.update(version=99)))
    with pytest.raises(frame_file.FrameFileError, match="not a morpho-frame-export/frame"):
        frame_file.load_frame_export(rewritten(lambda plain, _: plain.update(kind="tile")))
    with pytest.raises(frame_file.FrameFileError, match="array a0 it refers to is missing"):
        frame_file.load_frame_export(rewritten(lambda _, arrays: arrays.pop("a0")))
    with pytest.raises(frame_file.FrameFileError, match="vertices is not an"):
        frame_file.load_frame_export(rewritten(
            lambda _, arrays: arrays.update(a0=np.zeros(5, np.float32))))    # the quad's vertices
    whole = path.read_bytes()
    for cut in (10, 200, len(whole) - 1):     # the magic, the header, the last array's bytes
        damaged = tmp_path / f"damaged{cut}.export"
        damaged.write_bytes(whole[:cut])
        with pytest.raises(frame_file.FrameFileError, match="not a readable frame export"):
            frame_file.load_frame_export(damaged)
    version1 = tmp_path / "version1.npz"        # what the Morpho before this one wrote
    np.savez(version1, __plain__=np.frombuffer(b"{}", np.uint8))
    with pytest.raises(frame_file.FrameFileError, match="version 1 of the frame export"):
        frame_file.load_frame_export(version1)
    with pytest.raises(frame_file.FrameFileError, match="cannot be stored"):
        frame_file.dump_frame_export(tmp_path / "x.npz", data, {"bad": {1, 2}})
    with pytest.raises(frame_file.FrameFileError, match="object array"):
        frame_file.dump_frame_export(tmp_path / "x.npz", data, {"bad": np.array([None, 1])})
    with pytest.raises(frame_file.FrameFileError, match="structured array"):
        frame_file.dump_frame_export(tmp_path / "x.npz", data, {"bad": np.zeros(2, [("a", "<f4")])})


def test_the_arrays_map_the_file_copy_on_write_and_outside_arrays_are_refused(tmp_path):
    path = tmp_path / "arrays.export"
    values = {"v": np.arange(12, dtype=np.float32).reshape(3, 4), "empty": np.zeros((0, 3), np.uint32),
              "scalar": np.array(2.5), "strided": np.arange(10, dtype=np.int64)[::3]}
    frame_file.write_plain(path, values, "tile")
    before = path.read_bytes()
    loaded = frame_file.read_plain(path, "tile")
    same(values["v"], loaded["v"])
    same(values["empty"], loaded["empty"]); same(values["scalar"], loaded["scalar"])
    same(np.ascontiguousarray(values["strided"]), loaded["strided"])
    loaded["v"][0, 0] = 99.0                     # writable, and the file stays as it was
    assert path.read_bytes() == before and frame_file.read_plain(path, "tile")["v"][0, 0] == 0.0
    plain, arrays = frame_file.read_container(path)
    plain["arrays"] = {"a0": {"dtype": "<f4", "shape": [3, 4], "offset": 10 ** 9}}
    text = json.dumps(plain).encode()
    with open(path, "wb") as handle:
        handle.write(frame_file.MAGIC + len(text).to_bytes(8, "little") + text)
    with pytest.raises(frame_file.FrameFileError, match="lies outside the file"):
        frame_file.read_plain(path, "tile")


def test_records_are_made_as_dataclasses_makes_them():
    """scene_data.record stands in for dataclasses.dataclass (whose import a farm tile skips)."""
    import dataclasses

    def fields(default_factory):
        return {"__annotations__": {"name": "str", "size": "int", "tags": "list"}, "size": 2,
                "tags": default_factory(list)}

    ours = record(type("Item", (), fields(field)))
    theirs = dataclasses.dataclass(type("Item", (), fields(lambda f: dataclasses.field(default_factory=f))))
    for cls in (ours, theirs):
        a, b = cls("a"), cls(name="a", size=2)
        assert (a.name, a.size, a.tags) == ("a", 2, []) and a == b and a.tags is not b.tags
        assert cls("a", 3, ["x"]).tags == ["x"] and cls("a", 3) != a and a != ("a", 2, [])
        assert repr(cls("a", 3)) == "Item(name='a', size=3, tags=[])"
        for wrong in (lambda: cls(), lambda: cls("a", colour=1), lambda: cls("a", 1, [], 4), lambda: hash(a)):
            with pytest.raises(TypeError):
                wrong()
        assert "tags" not in cls.__dict__ and cls.size == 2
    assert ours.__record_fields__ == tuple(f.name for f in dataclasses.fields(theirs))
    assert MeshData.__record_fields__[:3] == ("name", "vertices", "triangles")
    with pytest.raises(TypeError, match="'late' without a default follows one with a default"):
        record(type("Bad", (), {"__annotations__": {"early": "int", "late": "int"}, "early": 1}))


def test_memoryviews_map_the_files_own_pages_without_copying_them(tmp_path):
    """arrays="memoryview" (a farm tile reading its export, the merge reading 16 tiles of 133 MB)
    maps the file read-only: the views are the page cache's pages, not copies. A writable
    private mapping with MAP_POPULATE (numpy's copy-on-write arrays) copies every page at once:
    a page fault each, ~13 µs on this VM (docs/FARM.md, session 10). So reading an 8 MB file's
    views must not take a fault per page, and they are read-only and hold the file's values."""
    import resource

    pixels = np.random.default_rng(3).random((540, 960, 4), dtype=np.float32)
    path = tmp_path / "tile.tile"
    frame_file.write_plain(path, {"passes": {"Combined": pixels}}, "tile")
    path.read_bytes()                                   # in the page cache, as a tile the merge reads
    pages = pixels.nbytes // 4096
    before = resource.getrusage(resource.RUSAGE_SELF).ru_minflt
    views = frame_file.read_plain(path, "tile", arrays="memoryview")
    combined = views["passes"]["Combined"]
    faults = resource.getrusage(resource.RUSAGE_SELF).ru_minflt - before
    assert faults < pages // 8, (faults, pages)          # a copy faults once per page: ~2,000 here
    assert combined.readonly and combined.shape == pixels.shape
    assert np.array_equal(np.asarray(combined), pixels)
    writable = frame_file.read_plain(path, "tile")["passes"]["Combined"]    # numpy's: its own copy
    writable[0, 0, 0] = -1.0
    assert np.asarray(combined)[0, 0, 0] == pixels[0, 0, 0]
