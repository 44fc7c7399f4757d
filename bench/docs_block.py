"""Generated blocks inside hand-written docs: the text between `<!-- NAME:begin -->` and
`<!-- NAME:end -->` is replaced by a benchmark run; everything else is left as written."""
import pathlib


def _markers(name):
    return f"<!-- {name}:begin -->", f"<!-- {name}:end -->"


def replace_block(path, name, content, heading=None):
    """Writes `content` into block `name` of `path`. A file without the block gets it appended
    under `heading` (a Markdown heading line) so that a first run creates the section."""
    path = pathlib.Path(path)
    text = path.read_text() if path.exists() else ""
    begin, end = _markers(name)
    block = f"{begin}\n{content.rstrip()}\n{end}"
    start = text.find(begin)
    if start < 0:
        prefix = text.rstrip() + "\n\n" if text.strip() else ""
        title = f"{heading}\n\n" if heading else ""
        path.write_text(f"{prefix}{title}{block}\n")
        return
    stop = text.find(end, start)
    if stop < 0:
        raise ValueError(f"{path}: '{begin}' has no matching '{end}'")
    path.write_text(text[:start] + block + text[stop + len(end):])


def read_block(path, name):
    """The content of block `name`, or None."""
    text = pathlib.Path(path).read_text()
    begin, end = _markers(name)
    start = text.find(begin)
    if start < 0:
        return None
    stop = text.find(end, start)
    return text[start + len(begin):stop].strip("\n")
