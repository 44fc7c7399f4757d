"""OpenEXR scanline files in plain Python (standard library; numpy for whole frames and reading), for the farm's merge
without Blender: a split frame's multilayer EXR is written from its tiles' passes as Blender
writes it (merge_render.py), and read back for the tests.

The format is OpenEXR's "single-part scanline" file (openexr.com, "OpenEXR File Layout"):
magic and version, a header of named, typed attributes ending with an empty name, a table of
64-bit chunk offsets, then the chunks: (first row y, packed size, data). A chunk holds
`ROWS_PER_CHUNK[compression]` rows; inside it, row by row, every channel's values for the row,
channels in the header's (sorted) order. ZIP (Blender's default for float EXR): the chunk's
bytes are split into their even and odd bytes (two halves), delta-coded byte to byte (each byte
minus the one before + 128, modulo 256) and deflated by zlib; a chunk that does not get smaller
is stored as it is (OpenEXR's own rule, ImfZip.cpp). All lossless: the pixels read back bit for
bit. Only what Blender writes is supported: FLOAT or HALF channels without subsampling,
increasing rows, NO/ZIPS/ZIP compression.
"""

import os
import struct
import zlib

MAGIC = 20000630
NO_COMPRESSION, ZIPS_COMPRESSION, ZIP_COMPRESSION = 0, 2, 3
ROWS_PER_CHUNK = {NO_COMPRESSION: 1, ZIPS_COMPRESSION: 1, ZIP_COMPRESSION: 16}
HALF, FLOAT = 1, 2
_DTYPE_NAMES = {HALF: "<f2", FLOAT: "<f4"}
_ITEM_SIZES = {HALF: 2, FLOAT: 4}


def _numpy():
    """numpy, imported where it is used: the merge writes its chunks without it
    (write_pasted, with morpho_core's paste and pre-pass): ~0.17 CPU s less per merge."""
    import numpy
    return numpy


def _dtype(pixel_type):
    return _numpy().dtype(_DTYPE_NAMES[pixel_type])
LONG_NAMES = 0x400           # version flag: an attribute or channel name longer than 31 bytes
# zlib's level: OpenEXR 3.1's default ZIP level, 4 (what Blender 3.4 writes: the same bytes).
ZLIB_LEVEL = 4


class ExrError(ValueError):
    pass


def _cstring(text):
    data = text.encode("utf-8")
    if b"\0" in data:
        raise ExrError(f"a name holds a NUL byte: {text!r}")
    return data + b"\0"


def _attribute(name, kind, value):
    return _cstring(name) + _cstring(kind) + struct.pack("<i", len(value)) + value


def _channel_list(channels):
    return b"".join(_cstring(name) + struct.pack("<iB3xii", pixel_type, 0, 1, 1)
                    for name, pixel_type in channels) + b"\0"


def _box(x0, y0, x1, y1):
    return struct.pack("<iiii", x0, y0, x1, y1)


def string_attribute(value):
    return ("string", value.encode("utf-8"))


def _predict(data):
    """OpenEXR's ZIP pre-pass (ImfZip.cpp compress): even bytes then odd bytes, then each byte
    minus the one before, plus 128 (modulo 256). `data`: bytes or a contiguous array; returns a
    uint8 array (zlib takes it as it is, without a copy)."""
    np = _numpy()
    raw = np.frombuffer(data, np.uint8)
    half = (raw.size + 1) // 2
    split = np.empty_like(raw)
    if raw.size % 2 == 0:    # as little-endian 16-bit words: the even bytes are the low bytes
        words = raw.view("<u2")
        np.bitwise_and(words, 0xff, out=split[:half], casting="unsafe")
        np.right_shift(words, 8, out=split[half:], casting="unsafe")
    else:
        split[:half] = raw[0::2]
        split[half:] = raw[1::2]
    coded = np.empty_like(split)
    coded[:1] = split[:1]
    np.subtract(split[1:], split[:-1], out=coded[1:])
    coded[1:] += np.uint8(128)
    return coded


def _unpredict(data):
    np = _numpy()
    coded = np.frombuffer(data, np.uint8).astype(np.uint8)
    coded[1:] -= np.uint8(128)
    split = np.cumsum(coded, dtype=np.uint8)
    half = (split.size + 1) // 2
    raw = np.empty_like(split)
    raw[0::2] = split[:half]
    raw[1::2] = split[half:]
    return raw.tobytes()


def write(path, layers, width, height, attributes=(), compression=ZIP_COMPRESSION, pixel_type=FLOAT):
    """Writes `layers`, {channel name: (height, width) float32 array, rows from the top}, as a
    scanline EXR of `width` x `height` pixels (data and display window the whole frame).
    `attributes`: [(name, (type name, packed value))] besides the required ones (string_attribute
    packs a string); all are written sorted by name, as OpenEXR writes them."""
    np = _numpy()
    names = channel_order(layers)
    frame = np.empty((height, len(names), width), _dtype(pixel_type))
    for index, name in enumerate(names):
        plane = np.asarray(layers[name])
        if plane.shape != (height, width):
            raise ExrError(f"channel {name} is {plane.shape[1]}x{plane.shape[0]}, the image {width}x{height}")
        frame[:, index, :] = plane
    write_frame(path, names, frame, attributes, compression)


def channel_order(names):
    """`names` in OpenEXR's ChannelList order (by their UTF-8 bytes), the order of a file's
    channels and of write_frame's."""
    return sorted(names, key=lambda name: name.encode("utf-8"))


def write_frame(path, names, frame, attributes=(), compression=ZIP_COMPRESSION):
    """write() of a frame already laid out as the file holds it: `frame` a C-contiguous
    (height, channels, width) array of float32 (FLOAT) or float16 (HALF), rows from the top,
    its channels `names` in channel_order: row by row, each channel's values. A chunk's rows
    are contiguous in `frame`: its bytes as the file holds them, uncopied."""
    height, count, width = frame.shape
    if count != len(names) or not frame.flags.c_contiguous:
        raise ExrError(f"the frame is not a contiguous (height, {len(names)}, width) array")
    pixel_type = next((kind for kind, name in _DTYPE_NAMES.items() if frame.dtype == _numpy().dtype(name)), None)
    if pixel_type is None:
        raise ExrError(f"{frame.dtype} channels are not written here (float32 or float16)")
    _write_chunks(path, names, width, height, pixel_type, lambda y0, y1: frame[y0:y1], attributes, compression,
                  reused=False)


def write_rows(path, names, width, height, fill, attributes=(), compression=ZIP_COMPRESSION, pixel_type=FLOAT,
               prepass=None):
    """write() of a frame whose rows `fill(rows, y0)` pastes, a chunk at a time, into `rows`:
    a zeroed (n, channels, width) array of the file's layout (as write_frame's frame) for the
    rows y0 to y0 + n. The merge pastes its tiles so (merge_render.py): the frame is never held
    whole, and each chunk is compressed from one buffer that stays in the cache. `prepass`:
    prepass(data) -> the ZIP pre-pass of a chunk's bytes (_predict's; the merge passes
    morpho_core's, the same bytes in C), used before the next call."""
    buffer = _numpy().empty((ROWS_PER_CHUNK[compression], len(names), width), _dtype(pixel_type))

    def chunk(y0, y1):
        rows = buffer[:y1 - y0]
        rows.fill(0)
        fill(rows, y0)
        return rows

    _write_chunks(path, names, width, height, pixel_type, chunk, attributes, compression, reused=True,
                  prepass=prepass or _predict)


def write_pasted(path, names, width, height, paste, prepass, attributes=(), compression=ZIP_COMPRESSION):
    """write_rows() without numpy, for FLOAT channels: paste(rows, y0) fills `rows`, a writable
    float32 memoryview of a chunk's n x channels x width values (the file's layout) for the rows
    y0 to y0 + n (the merge: morpho_core.exr_paste_rows, which zeroes it first); `prepass`: the
    ZIP pre-pass of a chunk's bytes (morpho_core.exr_zip_prepass's), used before the next call."""
    buffer = bytearray(ROWS_PER_CHUNK[compression] * len(names) * width * _ITEM_SIZES[FLOAT])

    def chunk(y0, y1):
        rows = memoryview(buffer)[:(y1 - y0) * len(names) * width * _ITEM_SIZES[FLOAT]].cast("f")
        paste(rows, y0)
        return rows

    _write_chunks(path, names, width, height, FLOAT, chunk, attributes, compression, reused=True, prepass=prepass)


def _write_chunks(path, names, width, height, pixel_type, rows_of, attributes, compression, reused, prepass=_predict):
    """The file of channels `names` (channel_order) of `pixel_type` whose chunk of rows y0 to y1
    is rows_of(y0, y1), a C-contiguous (y1 - y0, channels, width) array or buffer of the
    values (`reused`: the same buffer for every chunk, so a chunk stored as it is gets copied)."""
    if not names:
        raise ExrError("an EXR needs at least one channel")
    if list(names) != channel_order(names):
        raise ExrError("the channels are not in OpenEXR's order (channel_order)")
    if pixel_type not in _ITEM_SIZES:
        raise ExrError(f"pixel type {pixel_type} is not written here (FLOAT or HALF)")
    long_names = any(len(name.encode("utf-8")) > 31 for name in names) or any(
        len(name.encode("utf-8")) > 31 for name, _ in attributes)
    header = [
        _attribute("channels", "chlist", _channel_list([(name, pixel_type) for name in names])),
        _attribute("compression", "compression", struct.pack("<B", compression)),
        _attribute("dataWindow", "box2i", _box(0, 0, width - 1, height - 1)),
        _attribute("displayWindow", "box2i", _box(0, 0, width - 1, height - 1)),
        _attribute("lineOrder", "lineOrder", struct.pack("<B", 0)),
        _attribute("pixelAspectRatio", "float", struct.pack("<f", 1.0)),
        _attribute("screenWindowCenter", "v2f", struct.pack("<ff", 0.0, 0.0)),
        _attribute("screenWindowWidth", "float", struct.pack("<f", 1.0)),
    ]
    header += [_attribute(name, kind, value) for name, (kind, value) in attributes]
    # OpenEXR keeps a header's attributes in a map by name and writes them in that order.
    header.sort(key=lambda attribute: attribute[:attribute.index(b"\0")])
    rows = ROWS_PER_CHUNK[compression]
    chunks = []
    for y0 in range(0, height, rows):
        view = memoryview(rows_of(y0, min(height, y0 + rows)))
        if (not view.c_contiguous or view.itemsize != _ITEM_SIZES[pixel_type]
                or view.nbytes != (min(height, y0 + rows) - y0) * len(names) * width * view.itemsize):
            raise ExrError(f"rows {y0}-: not a contiguous ({rows}, {len(names)}, {width}) block")
        data = view.cast("B")
        if compression != NO_COMPRESSION:
            packed = zlib.compress(prepass(data), ZLIB_LEVEL)
            if len(packed) < len(data):
                data = packed
        if reused and isinstance(data, memoryview):
            data = bytes(data)
        chunks.append((struct.pack("<ii", y0, len(data)), data))
    start = struct.pack("<ii", MAGIC, 2 | (LONG_NAMES if long_names else 0)) + b"".join(header) + b"\0"
    offset = len(start) + 8 * len(chunks)
    table = []
    for head, data in chunks:
        table.append(offset)
        offset += len(head) + len(data)
    partial = f"{path}.partial"
    with open(partial, "wb") as handle:
        handle.write(start)
        handle.write(struct.pack(f"<{len(table)}Q", *table))
        for head, data in chunks:
            handle.write(head)
            handle.write(data)
    os.replace(partial, path)        # a reader sees no file or the whole file


def _read_cstring(data, at):
    end = data.index(b"\0", at)
    return data[at:end].decode("utf-8"), end + 1


def _parse_value(kind, value):
    if kind == "string":
        return value.decode("utf-8")
    if kind == "float":
        return struct.unpack("<f", value)[0]
    if kind == "int":
        return struct.unpack("<i", value)[0]
    if kind == "box2i":
        return struct.unpack("<iiii", value)
    if kind == "v2f":
        return struct.unpack("<ff", value)
    if kind in ("compression", "lineOrder"):
        return value[0]
    if kind == "chlist":
        channels, at = [], 0
        while value[at:at + 1] != b"\0":
            name, at = _read_cstring(value, at)
            pixel_type, _, x_sampling, y_sampling = struct.unpack_from("<iB3xii", value, at)
            at += 16
            channels.append((name, pixel_type, x_sampling, y_sampling))
        return channels
    return value


def read_header(data):
    """({attribute name: (type name, value)}, where the offset table starts) of an EXR's bytes."""
    magic, version = struct.unpack_from("<ii", data, 0)
    if magic != MAGIC:
        raise ExrError("not an OpenEXR file")
    if version & 0xff != 2 or version & ~(0xff | LONG_NAMES):
        raise ExrError(f"an OpenEXR file this reader does not read (version field {version:#x}: tiled, deep or "
                       "multi-part)")
    attributes, at = {}, 8
    while data[at:at + 1] != b"\0":
        name, at = _read_cstring(data, at)
        kind, at = _read_cstring(data, at)
        (size,) = struct.unpack_from("<i", data, at)
        at += 4
        attributes[name] = (kind, _parse_value(kind, data[at:at + size]))
        at += size
    return attributes, at + 1


def read(path):
    """(header attributes {name: (type, value)}, {channel: (height, width) array}) of a scanline
    EXR: the tests' independent reader of what write() and Blender write."""
    with open(path, "rb") as handle:
        data = handle.read()
    attributes, at = read_header(data)
    x0, y0, x1, y1 = attributes["dataWindow"][1]
    width, height = x1 - x0 + 1, y1 - y0 + 1
    compression = attributes["compression"][1]
    if compression not in ROWS_PER_CHUNK:
        raise ExrError(f"compression {compression} is not read here")
    channels = attributes["channels"][1]
    np = _numpy()
    if any(xs != 1 or ys != 1 or kind not in _ITEM_SIZES for _, kind, xs, ys in channels):
        raise ExrError("subsampled or integer channels are not read here")
    rows = ROWS_PER_CHUNK[compression]
    count = (height + rows - 1) // rows
    offsets = struct.unpack_from(f"<{count}Q", data, at)
    planes = {name: np.empty((height, width), _dtype(kind)) for name, kind, _, _ in channels}
    row_bytes = sum(_ITEM_SIZES[kind] for _, kind, _, _ in channels) * width
    for offset in offsets:
        first, size = struct.unpack_from("<ii", data, offset)
        packed = data[offset + 8:offset + 8 + size]
        n = min(rows, y0 + height - first)
        raw = packed if size == n * row_bytes else _unpredict(zlib.decompress(packed))
        at_row = 0
        for row in range(first - y0, first - y0 + n):
            for name, kind, _, _ in channels:
                planes[name][row] = np.frombuffer(raw, _dtype(kind), width, at_row)
                at_row += _ITEM_SIZES[kind] * width
    return attributes, planes
