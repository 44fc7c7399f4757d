"""Runs the real Blender (`blender -b`) in a subprocess with the built add-on, for pytest.

Blender's exit code does not tell whether a render worked (shared/TOOLCHAIN.md): every run is
checked for Python tracebacks and crash reports in its output, and scripts report through a
JSON file they must write.
"""

import json
import os
import pathlib
import shutil
import signal
import subprocess
import time

ROOT = pathlib.Path(__file__).resolve().parents[2]
BUILD_DIR = pathlib.Path(os.environ.get("MORPHO_BUILD_DIR", ROOT / "build"))
ADDON_SCRIPTS = BUILD_DIR / "addon"           # BLENDER_USER_SCRIPTS: addons/morpho inside
ADDON_SOURCE = ROOT / "python_addon" / "morpho"
SCRIPTS = pathlib.Path(__file__).resolve().parent / "scripts"
BLENDER = os.environ.get("MORPHO_BLENDER", "blender")

FAILURE_MARKERS = ("Traceback (most recent call last)", "Segmentation fault", "blender.crash.txt")


class BlenderRun:
    def __init__(self, completed):
        self.returncode = completed.returncode
        self.output = completed.stdout

    def failures(self):
        return [marker for marker in FAILURE_MARKERS if marker in self.output]

    def assert_clean(self):
        assert not self.failures(), f"Blender output shows a failure:\n{self.output[-6000:]}"

    def lines(self, prefix):
        return [line for line in self.output.splitlines() if line.startswith(prefix)]


def find_blender():
    path = shutil.which(BLENDER)
    if path is None:
        raise RuntimeError(f"Blender not found ({BLENDER!r}); install the 'blender' package "
                           "(scripts/install_deps.sh) or set MORPHO_BLENDER")
    return path


def stale_addon_files(addon_dir=ADDON_SCRIPTS / "addons" / "morpho"):
    """Source files of python_addon/morpho that differ from the packaged add-on in the build."""
    stale = []
    for source in ADDON_SOURCE.rglob("*.py"):
        built = addon_dir / source.relative_to(ADDON_SOURCE)
        if not built.exists() or built.read_bytes() != source.read_bytes():
            stale.append(str(source.relative_to(ROOT)))
    return stale


def run_blender(args, user_scripts=ADDON_SCRIPTS, timeout=600, env=None):
    """`blender -b --factory-startup <args>`, stdout and stderr together."""
    environment = dict(os.environ, BLENDER_USER_SCRIPTS=str(user_scripts), **(env or {}))
    completed = subprocess.run(
        [find_blender(), "-b", "--factory-startup", *map(str, args)],
        stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, timeout=timeout,
        env=environment, cwd=str(ROOT),
    )
    return BlenderRun(completed)


# Blender's real UI on a virtual X display (shared/TOOLCHAIN.md, "Blender under Xvfb").
XVFB_SCREEN = "-screen 0 1600x1000x24"


def run_blender_ui(args, window=(1000, 700), user_scripts=ADDON_SCRIPTS, timeout=900):
    """Blender with a window (`xvfb-run blender --factory-startup -p 0 0 W H <args>`), stdout and
    stderr together. Needs the Debian packages xvfb, xauth and libgl1-mesa-dri."""
    xvfb = shutil.which("xvfb-run")
    if xvfb is None:
        raise RuntimeError("xvfb-run not found: install xvfb, xauth and libgl1-mesa-dri (scripts/install_deps.sh)")
    environment = dict(os.environ, BLENDER_USER_SCRIPTS=str(user_scripts))
    completed = subprocess.run(
        [xvfb, "-a", "-s", XVFB_SCREEN, find_blender(), "--factory-startup", "-p", "0", "0", str(window[0]),
         str(window[1]), *map(str, args)],
        stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, timeout=timeout, env=environment, cwd=str(ROOT))
    return BlenderRun(completed)


def run_script(script, out_dir, *args, user_scripts=ADDON_SCRIPTS, timeout=600):
    """Runs tests/blender/scripts/<script> inside Blender; it writes <out_dir>/results.json.

    Returns (results dict, BlenderRun). Fails when the script raised or wrote nothing."""
    out_dir = pathlib.Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    run = run_blender(["--python-exit-code", "1", "--python", SCRIPTS / script, "--",
                       out_dir, *args], user_scripts=user_scripts, timeout=timeout)
    results_path = out_dir / "results.json"
    assert run.returncode == 0 and results_path.exists(), (
        f"{script} failed (exit {run.returncode}):\n{run.output[-6000:]}")
    run.assert_clean()
    return json.loads(results_path.read_text()), run


def interrupt_blender(args, when, env=None, user_scripts=ADDON_SCRIPTS, timeout=60):
    """Starts `blender -b --factory-startup <args>`, sends SIGINT (what Ctrl-C in a terminal
    sends) once a line containing `when` is printed, and waits for Blender to exit.

    Returns (output, seconds from the signal to the exit), or (output, None) when the line never
    came."""
    command = [find_blender(), "-b", "--factory-startup", *map(str, args)]
    environment = dict(os.environ, BLENDER_USER_SCRIPTS=str(user_scripts), **(env or {}))
    process = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                               env=environment, cwd=str(ROOT))
    lines = []
    try:
        for line in process.stdout:
            lines.append(line)
            if when in line:
                break
        else:
            return "".join(lines), None
        sent = time.monotonic()
        process.send_signal(signal.SIGINT)
        lines.extend(process.stdout)
        process.wait(timeout=timeout)
        return "".join(lines), time.monotonic() - sent
    finally:
        if process.poll() is None:
            process.kill()
            process.wait()
