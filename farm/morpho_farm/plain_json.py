"""JSON text through the C scanner and encoder that the json package itself runs (`_json`),
without importing the json package.

Why: every farm task is a fresh Python, and a split frame has one per tile. `import json` costs
such a process ~0.012 CPU s and ~300 page faults on the 2-core VM of docs/FARM.md (session 12:
`python3 -S -c "import os, json"` against `"import os, _json"`, 25 runs interleaved): json.decoder
imports re, re imports enum, functools and collections, and json compiles its regular
expressions in pure Python (re._compiler) at import. The records a task reads and writes (the
job's plan, the state files, a tile's request) need none of that: `_json.make_scanner` and
`_json.make_encoder` are what json.loads and json.dumps call for them, so the text is the same
(json.dumps without indent: ", " and ": ", keys as given or sorted, non-ASCII escaped, NaN and
Infinity as json writes them). Malformed text is handed to json itself, which raises its usual
JSONDecodeError (a ValueError). A Python without `_json` uses json.

The add-on carries the same module (python_addon/morpho/export/plain_json.py) for the frame
files a tile reads and writes: the two are shipped apart (the job's tool/ copy, the add-on's
zip), so neither can import the other's.
"""

try:
    import _json
except ImportError:     # another Python: json's own (pure Python) scanner and encoder
    _json = None

_WHITESPACE = " \t\n\r"


class _Decoding:
    """The attributes json.decoder.JSONDecoder() hands the C scanner (json.loads' defaults)."""
    strict = True
    object_hook = None
    object_pairs_hook = None
    parse_float = float
    parse_int = int
    parse_constant = {"-Infinity": float("-inf"), "Infinity": float("inf"), "NaN": float("nan")}.__getitem__


def _not_serializable(value):
    raise TypeError(f"Object of type {value.__class__.__name__} is not JSON serializable")


_scan = _json.make_scanner(_Decoding()) if _json else None


def loads(text):
    """json.loads(text) (str or UTF-8 bytes)."""
    if isinstance(text, (bytes, bytearray)):
        text = text.decode("utf-8")
    if _scan is not None:
        start = len(text) - len(text.lstrip(_WHITESPACE))
        try:
            value, end = _scan(text, start)
        except (StopIteration, ValueError):
            value, end = None, -1
        if end >= 0 and not text[end:].strip(_WHITESPACE):
            return value
    import json        # not JSON: json raises its JSONDecodeError with the position
    return json.loads(text)


def dumps(value, sort_keys=False):
    """json.dumps(value, sort_keys=sort_keys): one line, ASCII."""
    if _json is None:
        import json
        return json.dumps(value, sort_keys=sort_keys)
    encode = _json.make_encoder({}, _not_serializable, _json.encode_basestring_ascii, None, ": ", ", ",
                                sort_keys, False, True)
    return "".join(encode(value, 0))


def load(handle):
    return loads(handle.read())


def dump(value, handle, sort_keys=False):
    handle.write(dumps(value, sort_keys=sort_keys))
