"""On a farm node, without Blender: writes a split frame's multilayer EXR from its tiles' passes.

    python3 merge_render.py REQUEST.json

REQUEST (written by task.py run_merge): the frame's size, the file to write, the add-on's
folder (its export/frame_file.py reads the tiles, its morpho_core names the Cryptomatte
metadata), for each view layer its passes (name, channel ids, type, as the export registered
them in Blender) and its tiles' files, and the metadata fields Blender would stamp (from the
export, morpho_farm/stamp.py).

What Blender's merge writes for an OPEN_EXR_MULTILAYER frame, this writes (exr.py): the
channels "<view layer>.<pass>.<channel>" of every pass, 32-bit float, ZIP at OpenEXR's level,
rows from the top; the header's "BlenderMultiChannel" (how Blender knows a multilayer file),
the Cryptomatte manifests as the engine stamps them, and the metadata fields; non-finite values
become 0 as the result writer makes them. The file is byte for byte Blender's own but for the
fields of the moment (Date, Render Time); tests/farm checks it. Frames Blender must write
(another format, the compositor, ...: blender_task.py python_merge_blockers) are merged in
Blender instead."""

import json
import sys
import time

import exr
import stamp
from tile_render import fail, import_addon, seconds_text, warn

MERGE_MODULES = ("export.frame_file", "export.passes")
BLENDER_MULTICHANNEL = "Blender V2.55.1 and newer"   # Blender's imb_exr marker of a multilayer file


def layer_channels(layer, passes, tiles, frame_file, width, height):
    """{channel name: (height, width) float32 plane, rows from the top} of a view layer, its
    Cryptomatte manifests, and how many non-finite values became 0."""
    import numpy as np

    planes, cryptomatte, bad = {}, {}, 0
    for name, channel_ids, _ in passes:
        for channel in channel_ids:
            planes[f"{layer}.{name}.{channel}"] = np.zeros((height, width), np.float32)
    found = set()
    for path in tiles:
        try:
            part = frame_file.read_plain(path, "tile")
        except (frame_file.FrameFileError, OSError) as error:
            fail(f"cannot read the tile {path}: {error}")
        x0, y0, x1, y1 = part["region"]          # rows from the top, as the core counts
        for name, channel_ids, _ in passes:
            pixels = part["passes"].get(name)
            if pixels is None:
                continue
            found.add(name)
            if pixels.shape != (y1 - y0, x1 - x0, len(channel_ids)):
                fail(f"tile {path}: pass {name} is {pixels.shape}, its region {x1 - x0}x{y1 - y0}x{len(channel_ids)}")
            if part["rows_bottom_up"]:
                pixels = pixels[::-1]
            for index, channel in enumerate(channel_ids):
                target = planes[f"{layer}.{name}.{channel}"][y0:y1, x0:x1]
                target[...] = pixels[:, :, index]
                finite = np.isfinite(target)
                if not finite.all():
                    bad += int(finite.size - np.count_nonzero(finite))
                    target[~finite] = 0.0
        cryptomatte = cryptomatte or part["cryptomatte"]   # the scene's names: the same in every tile
    missing = [name for name, _, _ in passes if name not in found]
    if missing:
        warn(f"the tiles hold no passes {', '.join(missing)}")
    return planes, cryptomatte, bad


def main():
    with open(sys.argv[1]) as handle:
        request = json.load(handle)
    start = time.perf_counter()
    (frame_file, passes_module), core = import_addon(request["addon"], MERGE_MODULES)
    width, height = request["width"], request["height"]
    channels, metadata, bad = {}, {}, 0
    for layer in request["layers"]:
        planes, cryptomatte, replaced = layer_channels(layer["layer"], layer["passes"], layer["tiles"], frame_file,
                                                       width, height)
        channels.update(planes)
        metadata.update(passes_module.cryptomatte_metadata(layer["layer"], cryptomatte,
                                                           core.cryptomatte_metadata_prefix))
        bad += replaced
    if bad:
        warn(f"{bad} non-finite pixel values were written as 0")
    read_seconds = time.perf_counter() - start
    metadata.update(request["stamp"])
    metadata.update(stamp.dynamic_fields(request["stamp_dynamic"], request["render_seconds"]))
    metadata["BlenderMultiChannel"] = BLENDER_MULTICHANNEL
    start = time.perf_counter()
    exr.write(request["image"], channels, width, height,
              [(name, exr.string_attribute(str(value))) for name, value in metadata.items()])
    write_seconds = time.perf_counter() - start
    with open(request["outputs"], "w") as handle:
        json.dump({"image": request["image"], "non_finite": bad}, handle)
    print(f"Merged {sum(len(layer['tiles']) for layer in request['layers'])} tiles | Read "
          f"{seconds_text(read_seconds)} | Write {seconds_text(write_seconds)}", flush=True)


if __name__ == "__main__":
    main()
