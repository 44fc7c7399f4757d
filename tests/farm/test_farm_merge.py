"""The merge of a split frame without Blender (farm/morpho_farm/merge_render.py): its EXR writer
against OpenImageIO's reader and writer, and its metadata fields against the ones Blender
itself writes. (test_farm_cluster.py checks merged frames against local renders, in files and
read back in Blender.)"""
import json
import subprocess
import sys

import numpy as np
import pytest

from farm_harness import HERE, harness
from morpho_farm import exr, stamp

sys.path.insert(0, str(HERE.parents[1] / "farm" / "morpho_farm"))   # merge_render's own imports (exr, tile_render)


def planes(height, width, seed=3):
    rng = np.random.default_rng(seed)
    smooth = np.linspace(0.0, 4.0, height * width, dtype=np.float32).reshape(height, width)
    noise = rng.integers(0, 2 ** 23, (height, width)).astype(np.uint32) | np.uint32(0x3f800000)   # [1, 2) floats
    return {"ViewLayer.Combined.R": smooth, "ViewLayer.Combined.G": smooth * 0.5,
            "ViewLayer.Combined.B": noise.view(np.float32), "ViewLayer.Combined.A": np.ones((height, width), np.float32),
            "ViewLayer.Depth.Z": rng.standard_normal((height, width)).astype(np.float32) * 100.0,
            "A long view layer name beyond 31 bytes.Normal.X": smooth[::-1].copy()}


@pytest.mark.parametrize("compression", [exr.ZIP_COMPRESSION, exr.NO_COMPRESSION])
def test_openimageio_reads_what_the_writer_writes_bit_for_bit(tmp_path, compression):
    """37 rows: a last ZIP chunk of 5 rows; random mantissas: chunks zlib cannot shrink, stored
    as they are. OIIO decodes the file and writes it again uncompressed; both read back bit for
    bit, with the header's string attributes."""
    height, width = 37, 29
    channels = planes(height, width)
    path, plain = tmp_path / "written.exr", tmp_path / "by_oiio.exr"
    exr.write(path, channels, width, height, [("Camera", exr.string_attribute("Camera")),
                                              ("cryptomatte/0123abc/manifest", exr.string_attribute('{"Ball":"1"}'))],
              compression=compression)
    subprocess.run(["oiiotool", str(path), "--compression", "none", "-d", "float", "-o", str(plain)], check=True)
    for source in (path, plain):
        attributes, read = exr.read(source)
        assert sorted(read) == sorted(channels, key=str.encode)
        for name, values in channels.items():
            assert read[name].dtype == np.float32 and np.array_equal(read[name].view(np.uint32), values.view(np.uint32)), name
        assert attributes["Camera"] == ("string", "Camera")
        assert attributes["cryptomatte/0123abc/manifest"] == ("string", '{"Ball":"1"}')
    info = subprocess.run(["oiiotool", "--info", "-v", str(path)], capture_output=True, text=True, check=True).stdout
    assert ("zip" if compression == exr.ZIP_COMPRESSION else "none") in info


@pytest.mark.parametrize("paste", ["numpy", "core"])
def test_tiles_pasted_a_chunk_at_a_time_write_the_bytes_of_the_whole_frame(tmp_path, paste):
    """The merge pastes its tiles into one ZIP chunk at a time (merge_render.FrameRows and
    exr.write_rows with numpy; merge_render.CorePaste and exr.write_pasted with morpho_core's
    exr_paste_rows and memoryviews, the merge's own since session 9: no numpy) instead of holding
    the frame: the file is byte for byte the whole (height, channels, width) frame's, across tile
    edges that cut chunks (rows 13, columns 10), tiles stored bottom-up, a last chunk of 5 rows,
    and a NaN and an inf written as 0 (counted)."""
    import merge_render

    height, width = 37, 29
    channels = planes(height, width)
    names = exr.channel_order(list(channels))
    frame = np.ascontiguousarray(np.stack([channels[name] for name in names], axis=1))
    frame[20, 2, 11] = np.nan
    frame[3, 0, 12] = -np.inf
    pieces = []
    for y0, y1 in ((0, 13), (13, 37)):
        for x0, x1 in ((0, 10), (10, 29)):
            pixels = frame[y0:y1, :, x0:x1].transpose(0, 2, 1).copy()          # a tile: (rows, columns, channels)
            bottom_up = bool(x0)
            if bottom_up:                              # stored bottom-up, as a tile file may hold them
                pixels = pixels[::-1].copy()
            if paste == "core":                        # as the merge reads them: read-only memoryviews
                pixels = memoryview(pixels.tobytes()).cast("f", pixels.shape)
            pieces.append((y0, y1, x0, x1, pixels, bottom_up, [(place, place) for place in range(len(names))]))
    attributes = [("Camera", exr.string_attribute("Camera"))]
    if paste == "core":
        sys.path.insert(0, str(harness.BUILD_DIR / "python"))
        import morpho_core
        rows = merge_render.CorePaste(morpho_core, pieces, len(names), width)
        exr.write_pasted(tmp_path / "pasted.exr", names, width, height, rows, merge_render.core_prepass(morpho_core),
                         attributes)
    else:
        rows = merge_render.FrameRows(pieces)
        exr.write_rows(tmp_path / "pasted.exr", names, width, height, rows, attributes)
    whole = np.nan_to_num(frame, nan=0.0, posinf=0.0, neginf=0.0)
    exr.write_frame(tmp_path / "whole.exr", names, whole, attributes)
    assert rows.non_finite == 2
    assert (tmp_path / "pasted.exr").read_bytes() == (tmp_path / "whole.exr").read_bytes()


def test_the_cores_paste_checks_its_pieces():
    sys.path.insert(0, str(harness.BUILD_DIR / "python"))
    import morpho_core

    rows = memoryview(bytearray(2 * 3 * 4 * 4)).cast("f")
    pixels = np.ones((2, 4, 3), np.float32)
    assert morpho_core.exr_paste_rows(rows, 0, 3, 4, [(0, 2, 0, 4, pixels, False, [(0, 2), (2, 0)])]) == 0
    assert list(rows[:4]) == [1.0] * 4 and list(rows[4:8]) == [0.0] * 4
    with pytest.raises(ValueError, match="rows x channels x width"):
        morpho_core.exr_paste_rows(memoryview(bytearray(20)).cast("f"), 0, 3, 4, [])
    with pytest.raises(ValueError, match="inside the frame's width"):
        morpho_core.exr_paste_rows(rows, 0, 3, 4, [(0, 2, 1, 5, pixels, False, [(0, 0)])])
    with pytest.raises(ValueError, match="C-contiguous float32"):
        morpho_core.exr_paste_rows(rows, 0, 3, 4, [(0, 2, 0, 4, pixels[:, ::-1], False, [(0, 0)])])
    with pytest.raises(ValueError, match="out of range"):
        morpho_core.exr_paste_rows(rows, 0, 3, 4, [(0, 2, 0, 4, pixels, False, [(3, 0)])])


@pytest.mark.parametrize("size", [0, 1, 2, 7, 4096, 983040 + 3])
def test_the_cores_zip_prepass_is_the_writers(size):
    """morpho_core's exr_zip_prepass (the merge's, in C) gives the bytes of exr.py's numpy
    pre-pass, for even and odd sizes, and checks its buffers."""
    sys.path.insert(0, str(harness.BUILD_DIR / "python"))
    import morpho_core

    data = np.random.default_rng(size).integers(0, 256, size, dtype=np.uint8)
    data[: size // 3] = 7                            # runs: deltas of 0 (the +128 path)
    out = bytearray(size)
    morpho_core.exr_zip_prepass(memoryview(data), out)
    assert bytes(out) == exr._predict(data).tobytes()
    with pytest.raises(ValueError, match="differ in size"):
        morpho_core.exr_zip_prepass(data, bytearray(size + 1))
    with pytest.raises(ValueError, match="C-contiguous"):
        morpho_core.exr_zip_prepass(np.zeros((4, 4), np.uint8)[:, ::2], bytearray(8))


def test_a_frame_blender_wrote_is_written_again_byte_for_byte(tmp_path, scene_blend):
    """The writer's bytes are OpenEXR's: a multilayer EXR Blender wrote (passes, Cryptomatte),
    read and written again with its own header fields, is the same file."""
    setup = tmp_path / "setup.py"
    setup.write_text("import bpy\nlayer = bpy.context.scene.view_layers[0]\n"
                     "layer.use_pass_cryptomatte_object = layer.use_pass_z = layer.use_pass_normal = True\n"
                     "bpy.context.scene.morpho.spectral_exr = ''\n")
    run = harness.run_blender(["--addons", "morpho", scene_blend, "--python", setup, "-E", "MORPHO",
                               "-o", tmp_path / "blender_####", "-F", "OPEN_EXR_MULTILAYER", "-t", "1", "-f", "2"])
    run.assert_clean()
    original = tmp_path / "blender_0002.exr"
    attributes, channels = exr.read(original)
    assert any(name.startswith("cryptomatte/") for name in attributes)
    assert len(channels) > 20
    again = tmp_path / "again.exr"
    (x0, y0, x1, y1) = attributes["dataWindow"][1]
    exr.write(again, channels, x1 - x0 + 1, y1 - y0 + 1,
              [(name, exr.string_attribute(value)) for name, (kind, value) in attributes.items() if kind == "string"])
    assert again.read_bytes() == original.read_bytes()


def test_the_metadata_fields_are_the_ones_blender_writes(tmp_path, scene_blend):
    """Every field of Output Properties > Metadata on (frame 30 of 1-250 at 25 fps, a marker,
    a note, the lens): what the export predicts is what Blender writes, and the fields of the
    moment (Date, Render Time, Memory, Hostname) are the ones Blender writes too."""
    run = harness.run_blender(["--addons", "morpho", scene_blend, "--python", HERE / "scripts" / "stamp_check.py",
                               "--", tmp_path])
    run.assert_clean()
    import json
    line = next(line for line in run.output.splitlines() if line.startswith("STAMP-CHECK "))
    check = json.loads(line.split(" ", 1)[1])
    written, predicted = check["written"], check["predicted"]
    assert predicted["Time"] == "00:00:01:05" and predicted["Marker"] == "Hero"
    own = {name for name in written if name.startswith("cryptomatte/")} | {"BlenderMultiChannel"}
    assert set(written) - own == set(predicted) | set(check["dynamic"])
    assert {name: written[name] for name in predicted} == predicted
    dynamic = stamp.dynamic_fields(check["dynamic"], 0.06)
    assert set(dynamic) == set(check["dynamic"]) == set(stamp.DYNAMIC)
    assert dynamic["Memory"] == written["Memory"] and dynamic["Hostname"] == written["Hostname"]
    assert len(dynamic["Date"]) == len(written["Date"]) and len(dynamic["RenderTime"]) == len(written["RenderTime"])


@pytest.mark.parametrize("frame, fps, expected", [(2, 24.0, "00:00:00:02"), (30, 25.0, "00:00:01:05"),
                                                  (90061, 25.0, "01:00:02:11"), (47, 23.976, "00:00:01:23"),
                                                  (-3, 24.0, "-00:00:00:03")])
def test_timecodes_are_blenders_full_smpte(frame, fps, expected):
    assert stamp.smpte_timecode(frame, fps) == expected


def test_frame_numbers_and_render_times_are_formatted_as_blender_formats_them():
    assert stamp.frame_text(2, 3) == "2" and stamp.frame_text(7, 250) == "007" and stamp.frame_text(12, 10) == "12"
    assert stamp.render_time_text(0.04) == "00:00.04" and stamp.render_time_text(3725.5) == "01:02:05.50"


NO_NUMPY = r'''
import sys

sys.modules["numpy"] = None      # "import numpy" raises ImportError
sys.path.insert(0, sys.argv[1])
import merge_render
merge_render.main(sys.argv[2])
'''


def test_the_merge_writes_its_frame_without_numpy(tmp_path):
    """merge_render.py pastes (morpho_core.exr_paste_rows) and writes (exr.write_pasted) without
    numpy, whose import was ~0.17 CPU s of every merge: in a Python where importing numpy fails
    it writes the file the numpy writer writes from the same passes (two tiles, one bottom-up)."""
    sys.path.insert(0, str(harness.BUILD_DIR / "addon" / "addons"))
    from morpho.export import frame_file

    height, width = 21, 18
    rng = np.random.default_rng(5)
    combined = rng.random((height, width, 4), dtype=np.float32)
    depth = rng.random((height, width, 1), dtype=np.float32) * 10.0
    tiles = []
    for number, (y0, y1, bottom_up) in enumerate(((0, 9, False), (9, 21, True))):
        passes = {"Combined": combined[y0:y1], "Depth": depth[y0:y1]}
        if bottom_up:
            passes = {name: np.ascontiguousarray(pixels[::-1]) for name, pixels in passes.items()}
        path = tmp_path / f"tile_{number}.tile"
        frame_file.write_plain(path, {"passes": passes, "region": [0, y0, width, y1], "rows_bottom_up": bottom_up,
                                      "cryptomatte": {}, "layer": "ViewLayer"}, "tile")
        tiles.append(str(path))
    image = tmp_path / "merged.exr"
    request = {"name": "m", "width": width, "height": height, "image": str(image),
               "addon": str(harness.BUILD_DIR / "addon" / "addons" / "morpho"),
               "layers": [{"layer": "ViewLayer", "passes": [["Combined", "RGBA", "COLOR"], ["Depth", "Z", "VALUE"]],
                           "tiles": tiles}],
               "stamp": {"Camera": "Camera"}, "stamp_dynamic": [], "outputs": str(tmp_path / "outputs.json"),
               "render_seconds": 1.0}
    (tmp_path / "request.json").write_text(json.dumps(request))
    run = subprocess.run([sys.executable, "-c", NO_NUMPY, str(HERE.parents[1] / "farm" / "morpho_farm"),
                          str(tmp_path / "request.json")], capture_output=True, text=True, timeout=120)
    assert run.returncode == 0 and "Merged 2 tiles" in run.stdout, run.stdout + run.stderr
    channels = {f"ViewLayer.Combined.{c}": combined[..., i] for i, c in enumerate("RGBA")}
    channels["ViewLayer.Depth.Z"] = depth[..., 0]
    expected = tmp_path / "expected.exr"
    exr.write(expected, channels, width, height, [("BlenderMultiChannel", exr.string_attribute(
        "Blender V2.55.1 and newer")), ("Camera", exr.string_attribute("Camera"))])
    assert image.read_bytes() == expected.read_bytes()
