"""What every farm task process pays before it does its work (docs/FARM.md, session 12): a tile
task starts no module that imports enum (json, re, glob, signal.py, socket: ~0.012 CPU s and
~300 page faults of each of a split frame's processes on the VM of docs/FARM.md), its records
are json's text through json's own C scanner and encoder (plain_json.py), and a tile array's
batch script asks glibc for transparent huge pages for the tile's heap."""
import json
import math
import os
import pathlib
import subprocess
import sys

import pytest

from morpho_farm import cli, plain_json

ROOT = pathlib.Path(__file__).resolve().parents[2]
TOOL = ROOT / "farm" / "morpho-farm"
ADDON_PLAIN_JSON = ROOT / "python_addon" / "morpho" / "export" / "plain_json.py"

# Runs morpho-farm's own start in `python3 -S` (as the batch scripts run it), imports what a tile
# task imports (the node command's task module, the tile's renderer) and lists the modules that
# would bring enum's import, and site.
TASK_IMPORTS = r'''
import sys
tool = sys.argv[1]
code = open(tool).read().split("def node_command")[0]
exec(compile(code, tool, "exec"), {"__file__": tool})
from morpho_farm import task, tile_render
heavy = ("json", "re", "enum", "glob", "fnmatch", "signal", "socket", "selectors", "site", "contextlib")
print(sorted(m for m in sys.modules if m.split(".")[0] in heavy))
'''


def test_a_tile_tasks_process_imports_nothing_that_imports_enum():
    run = subprocess.run([sys.executable, "-S", "-c", TASK_IMPORTS, str(TOOL)], capture_output=True, text=True)
    assert run.returncode == 0, run.stderr[-2000:]
    assert run.stdout.split("\n")[0] == "[]", run.stdout


RECORDS = [
    {"state": "done", "cpu_seconds": 0.179416, "phases": {"bvh": 0.111, "render": 0.204}, "pid": 22031,
     "outputs": {"tile_files": {"ViewLayer": "/j/render/frame_0001_tile_0x0_0.tile"}, "spectral": []},
     "message": "frame 2, tile 1x0 (x 30-61, y 0-45): killed \"by\" SIGKILL\n\tnode: v\u00e9m \u2603", "warnings": [],
     "slurm_job": None, "ok": True, "nested": [[1, 2.5e-08, -3], (4, 5)], "big": 2 ** 70},
    [], {}, "text", 0.1, -0.0, 1e300, True, None,
]


@pytest.mark.parametrize("value", RECORDS)
@pytest.mark.parametrize("sort_keys", [False, True])
def test_plain_json_writes_and_reads_the_text_json_does(value, sort_keys):
    text = json.dumps(value, sort_keys=sort_keys)
    assert plain_json.dumps(value, sort_keys=sort_keys) == text
    assert repr(plain_json.loads(text)) == repr(json.loads(text))
    assert repr(plain_json.loads(" \n" + text + "\r\n")) == repr(json.loads(text))
    assert repr(plain_json.loads(text.encode("utf-8"))) == repr(json.loads(text))


def test_plain_json_writes_non_finite_numbers_as_json_and_refuses_what_json_refuses():
    values = [math.nan, math.inf, -math.inf]
    assert plain_json.dumps(values) == json.dumps(values) == "[NaN, Infinity, -Infinity]"
    back = plain_json.loads("[NaN, Infinity, -Infinity]")
    assert math.isnan(back[0]) and back[1:] == [math.inf, -math.inf]
    for bad in ("", "{", '{"a": 1} x', "[1,]", "nul", "{'a': 1}"):
        with pytest.raises(json.JSONDecodeError):     # json's own error, with its position
            plain_json.loads(bad)
    with pytest.raises(TypeError, match="not JSON serializable"):
        plain_json.dumps({"a": object()})


def test_the_addons_plain_json_is_the_farms():
    """Two copies (the add-on and the job's tool are shipped apart): the same code, docstring aside."""
    def code(path):
        text = pathlib.Path(path).read_text()
        return text[text.index('\n"""\n') + 5:]
    assert code(plain_json.__file__) == code(ADDON_PLAIN_JSON)


def test_only_tile_arrays_ask_for_huge_pages_and_the_nodes_own_tunables_come_first(tmp_path):
    tiles = [{"kind": "tile"}, {"kind": "tile"}]
    assert cli.tile_environment(tiles).startswith("GLIBC_TUNABLES=")
    assert cli.tile_environment([{"kind": "export"}]) == "" and cli.tile_environment([{"kind": "frame"}]) == ""
    assert cli.tile_environment(tiles + [{"kind": "export"}]) == ""     # a Blender would inherit them
    # The line as a batch script runs it (sh): the node's GLIBC_TUNABLES, then the tiles'.
    line = cli.tile_environment(tiles) + f"exec {sys.executable} -c 'import os; print(os.environ[\"GLIBC_TUNABLES\"])'"
    for before, expected in ((None, cli.TILE_MALLOC_TUNABLES),
                             ("glibc.pthread.rseq=0", "glibc.pthread.rseq=0:" + cli.TILE_MALLOC_TUNABLES)):
        env = {k: v for k, v in os.environ.items() if k != "GLIBC_TUNABLES"}
        if before:
            env["GLIBC_TUNABLES"] = before
        run = subprocess.run(["/bin/sh", "-c", line], capture_output=True, text=True, env=env)
        assert run.returncode == 0 and run.stdout.strip() == expected, run.stdout + run.stderr
