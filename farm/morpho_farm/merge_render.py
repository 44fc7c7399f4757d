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

import sys
import time

import exr
import plain_json     # not json: its imports (re, enum, ...) are ~0.012 CPU s of the merge's process
import stamp
from tile_render import fail, import_addon, seconds_text, warn

MERGE_MODULES = ("export.frame_file", "export.passes")
BLENDER_MULTICHANNEL = "Blender V2.55.1 and newer"   # Blender's imb_exr marker of a multilayer file


def frame_channels(layers):
    """The channel names "<view layer>.<pass>.<channel>" of every pass of `layers` (the
    request's), in the file's order (exr.channel_order)."""
    return exr.channel_order([f"{layer['layer']}.{name}.{channel}" for layer in layers
                              for name, channel_ids, _ in layer["passes"] for channel in channel_ids])


def layer_pieces(index, layer, passes, tiles, frame_file, arrays="numpy"):
    """The tiles' passes of view layer `layer` as pieces to paste (`index`: channel name -> its
    place in the file): ([(y0, y1, x0, x1, pixels, rows bottom-up, [(channel place, channel
    index)])], its Cryptomatte manifests). The tiles' files stay mapped, nothing is copied;
    `arrays`: the pixels as numpy arrays or memoryviews (frame_file.read_plain's)."""
    cryptomatte, pieces, found = {}, [], set()
    for path in tiles:
        try:
            part = frame_file.read_plain(path, "tile", arrays)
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
            places = [(index[f"{layer}.{name}.{channel}"], number) for number, channel in enumerate(channel_ids)]
            pieces.append((y0, y1, x0, x1, pixels, bool(part["rows_bottom_up"]), places))
        cryptomatte = cryptomatte or part["cryptomatte"]   # the scene's names: the same in every tile
    missing = [name for name, _, _ in passes if name not in found]
    if missing:
        warn(f"the tiles hold no passes {', '.join(missing)}")
    return pieces, cryptomatte


class FrameRows:
    """Pastes the pieces' rows into a chunk of the file's (rows, channels, width) layout
    (exr.write_rows), non-finite values as 0 (as the result writer makes them), counted: numpy's
    paste, for an add-on whose core has no exr_paste_rows (CorePaste)."""

    def __init__(self, pieces):
        self.pieces = pieces
        self.non_finite = 0

    def __call__(self, rows, first):
        import numpy as np

        last = first + rows.shape[0]
        for y0, y1, x0, x1, pixels, bottom_up, places in self.pieces:
            top, bottom = max(first, y0), min(last, y1)
            if top >= bottom:
                continue
            source = (pixels[::-1] if bottom_up else pixels)[top - y0:bottom - y0]
            for place, channel in places:
                rows[top - first:bottom - first, place, x0:x1] = source[:, :, channel]
        finite = np.isfinite(np.add.reduce(rows, axis=None, dtype=np.float64))
        if not finite:                           # the core never writes them: the usual path is one sum
            bad = ~np.isfinite(rows)
            self.non_finite += int(np.count_nonzero(bad))
            rows[bad] = 0.0


class CorePaste:
    """FrameRows' paste in morpho_core (exr_paste_rows) into exr.write_pasted's chunks, the
    pieces' pixels memoryviews: the merge without numpy (~0.17 CPU s of its import)."""

    def __init__(self, core, pieces, channels, width):
        self.core, self.pieces, self.channels, self.width = core, pieces, channels, width
        self.non_finite = 0

    def __call__(self, rows, first):
        self.non_finite += self.core.exr_paste_rows(rows, first, self.channels, self.width, self.pieces)


def core_prepass(core):
    """exr.write_rows' `prepass` with morpho_core's exr_zip_prepass (one buffer reused: each
    chunk is deflated before the next), or None for a core without it (numpy's)."""
    if not hasattr(core, "exr_zip_prepass"):
        return None
    buffer = bytearray()

    def prepass(data):
        nonlocal buffer
        if len(buffer) != len(data):
            buffer = bytearray(len(data))
        core.exr_zip_prepass(data, buffer)
        return buffer
    return prepass


def main(request_path=None):
    """Writes the frame of REQUEST (`request_path`, or the command line's); task.py also calls it
    in a forked child of the task's own process (task.merge_command)."""
    with open(request_path or sys.argv[1]) as handle:
        request = plain_json.load(handle)
    start = time.perf_counter()
    (frame_file, passes_module), core = import_addon(request["addon"], MERGE_MODULES)

    width, height = request["width"], request["height"]
    names = frame_channels(request["layers"])
    if not names:
        fail("the frame has no passes to write")
    index = {name: place for place, name in enumerate(names)}
    in_core = hasattr(core, "exr_paste_rows") and hasattr(core, "exr_zip_prepass")
    metadata, pieces = {}, []
    for layer in request["layers"]:
        layer_pieces_, cryptomatte = layer_pieces(index, layer["layer"], layer["passes"], layer["tiles"], frame_file,
                                                  "memoryview" if in_core else "numpy")
        pieces += layer_pieces_
        metadata.update(passes_module.cryptomatte_metadata(layer["layer"], cryptomatte,
                                                           core.cryptomatte_metadata_prefix))
    read_seconds = time.perf_counter() - start
    metadata.update(request["stamp"])
    metadata.update(stamp.dynamic_fields(request["stamp_dynamic"], request["render_seconds"]))
    metadata["BlenderMultiChannel"] = BLENDER_MULTICHANNEL
    start = time.perf_counter()
    attributes = [(name, exr.string_attribute(str(value))) for name, value in metadata.items()]
    if in_core:
        rows = CorePaste(core, pieces, len(names), width)
        exr.write_pasted(request["image"], names, width, height, rows, core_prepass(core), attributes)
    else:
        rows = FrameRows(pieces)
        exr.write_rows(request["image"], names, width, height, rows, attributes, prepass=core_prepass(core))
    write_seconds = time.perf_counter() - start
    if rows.non_finite:
        warn(f"{rows.non_finite} non-finite pixel values were written as 0")
    with open(request["outputs"], "w") as handle:
        plain_json.dump({"image": request["image"], "non_finite": rows.non_finite}, handle)
    print(f"Merged {sum(len(layer['tiles']) for layer in request['layers'])} tiles | Read "
          f"{seconds_text(read_seconds)} | Paste and write {seconds_text(write_seconds)}", flush=True)


if __name__ == "__main__":
    main()
