"""A task's Python starts without `site` (`python3 -S`, the batch scripts' command line) and
adds it only when an import needs it.

`site` costs every Python ~0.015 CPU s before the first line runs (measured in session 10 on
this VM: `python3 -c pass` 0.040 against `python3 -S -c pass` 0.025, 20 runs each at load 10):
it finds the site-packages folders and runs their .pth files, which import modules of their
own (Debian's setuptools, matplotlib's namespace packages, this machine's sandbox). A tile
task needs none of it (the standard library and the add-on's folder, which it puts on sys.path
itself), but some frames do: a tile whose view layer shows the hybrid passes of a render
without spectral work makes them with numpy (engine/layer_passes.py), a node's Python may be a
venv whose packages only `site` adds. So the finder below sits last on sys.meta_path: an import
that no other finder resolves runs `site.main()` once (what the interpreter would have done at
its start: site-packages, .pth files, sitecustomize) and is looked up again, so every import
that works in a Python with `site` works here; the cost is paid only by the processes that
need it.
"""

import sys


class SiteOnDemand:
    """The last finder on sys.meta_path: the first import nothing else finds adds `site`."""

    @classmethod
    def find_spec(cls, name, path=None, target=None):
        if cls not in sys.meta_path:
            return None
        sys.meta_path.remove(cls)     # once: site.main() imports modules of its own
        before = list(sys.path)
        import site
        site.main()
        if sys.path == before:        # nothing added (no site-packages): a genuine ImportError
            return None
        from importlib.machinery import PathFinder
        return PathFinder.find_spec(name, path, target)


def install():
    """Under `python3 -S` (sys.flags.no_site): `site` on demand. Otherwise nothing to do."""
    if sys.flags.no_site and SiteOnDemand not in sys.meta_path:
        sys.meta_path.append(SiteOnDemand)
