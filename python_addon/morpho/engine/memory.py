"""A check before rendering that the frame's buffers fit in memory, so that a huge resolution
gives a clear message instead of an allocation failure deep in the core or in Blender."""

# Per pixel: the core's film (RGB sum, coverage, sample count: 20 bytes), its RGBA result (16),
# the add-on's flipped copy (16), Blender's render result (16) and its display buffer (4), plus
# slack for the hybrid passes of later issues.
BYTES_PER_PIXEL = 80


def available_bytes(meminfo="/proc/meminfo"):
    """MemAvailable of Linux, or None where it cannot be read (the check is then skipped)."""
    try:
        with open(meminfo) as stream:
            for line in stream:
                if line.startswith("MemAvailable:"):
                    return int(line.split()[1]) * 1024
    except (OSError, ValueError, IndexError):
        pass
    return None


def memory_problem(width, height, available=None):
    """A message when a width x height render would not fit in memory, else None."""
    available = available_bytes() if available is None else available
    needed = width * height * BYTES_PER_PIXEL
    if available is None or needed <= available:
        return None
    return (f"a {width}x{height} render needs about {needed / 2**30:.1f} GiB of memory but only "
            f"{available / 2**30:.1f} GiB are available: lower the resolution (Output properties)")


def viewport_pixel_size(width, height, pixel_size, max_texture_size, available=None):
    """The Rendered viewport's resolution divider for a width x height region: the requested
    pixel size, doubled while the picture would not fit in memory or in a GPU texture.
    Returns (pixel size, warning or None)."""
    available = available_bytes() if available is None else available
    size = max(1, pixel_size)
    while size < 1 << 12:
        w, h = -(-width // size), -(-height // size)
        fits_memory = available is None or w * h * BYTES_PER_PIXEL <= available
        if fits_memory and max(w, h) <= max_texture_size:
            break
        size *= 2
    if size == pixel_size:
        return size, None
    return size, (f"the {width}x{height} viewport does not fit in memory or in a GPU texture at pixel size "
                  f"{pixel_size}: rendering at pixel size {size}")
