"""What the farm tests share: paths, the farm command against the test cluster, and EXR
comparisons by OpenImageIO's own tool (independent of the farm's code)."""
import os
import pathlib
import subprocess
import sys

HERE = pathlib.Path(__file__).resolve().parent
ROOT = HERE.parents[1]
sys.path.insert(0, str(ROOT / "tests" / "blender"))
sys.path.insert(0, str(ROOT / "farm"))
import harness  # noqa: E402

FARM = ROOT / "farm" / "morpho-farm"
CLUSTER = ROOT / "farm" / "local_cluster.py"
CLUSTER_DIR = harness.BUILD_DIR / "farm-test"
ADDON_ZIP = harness.BUILD_DIR / "morpho_addon.zip"
WIDTH, HEIGHT, SAMPLES = 61, 45, 4    # odd sizes: tile edges fall inside 8-pixel packets


def cluster_command(action):
    return subprocess.run([sys.executable, str(CLUSTER), action, "--dir", str(CLUSTER_DIR)],
                          capture_output=True, text=True, timeout=180)


def farm(conf, *args, env=None, timeout=600):
    """Runs farm/morpho-farm as a user would, against the test cluster."""
    environment = dict(os.environ, SLURM_CONF=conf, **(env or {}))
    return subprocess.run([sys.executable, str(FARM), *map(str, args)], capture_output=True, text=True,
                          timeout=timeout, env=environment)


def exr_difference(a, b, tolerance=0.0):
    """(whether every channel of every pixel agrees within `tolerance`, the largest difference
    oiiotool reports): OpenImageIO's own comparison, independent of the farm's code."""
    result = subprocess.run(["oiiotool", str(a), str(b), "--diff", "--fail", repr(tolerance), "--warn", "0"],
                            capture_output=True, text=True)
    worst = 0.0
    for line in result.stdout.splitlines():
        if "Max error" in line:
            worst = float(line.split("=", 1)[1].split()[0])
    return result.returncode == 0, worst, result.stdout


def channel_names(path):
    info = subprocess.run(["oiiotool", "--info", "-v", str(path)], capture_output=True, text=True, check=True).stdout
    return [line.split(":", 1)[1].strip() for line in info.splitlines() if "channel list" in line][0].split(", ")


def exr_metadata(path, leave_out=("Date", "RenderTime")):
    """{name: value} of the header attributes oiiotool lists (not the channels), without the
    fields of the moment a frame was written."""
    info = subprocess.run(["oiiotool", "--info", "-v", str(path)], capture_output=True, text=True, check=True).stdout
    fields = {}
    for line in info.splitlines()[2:]:
        name, _, value = line.strip().partition(": ")
        if name not in leave_out:
            fields[name] = value
    return fields
