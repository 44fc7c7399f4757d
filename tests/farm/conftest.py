"""Farm suites: farm/morpho-farm against a real single-node Slurm (munged, slurmctld, slurmd)
started for the session by farm/local_cluster.py in build/farm-test (apart from a `make farm-up`
cluster in build/farm, which they leave alone), and stopped at the end. The renders are
compared with the same frames rendered here by one plain `blender -b` run."""
import os
import pathlib
import shutil
import subprocess
import sys

import pytest

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
from farm_harness import ADDON_ZIP, CLUSTER_DIR, HEIGHT, HERE, SAMPLES, WIDTH, cluster_command, harness  # noqa: E402


SLURM_TOOLS = ("munged", "slurmctld", "slurmd", "sbatch", "squeue", "scancel", "sacct")


@pytest.fixture(scope="session")
def cluster():
    """SLURM_CONF of a running test cluster with an empty queue. Where Slurm is not installed
    (pytest run by hand on a machine without scripts/install_deps.sh) the cluster tests are
    skipped and say so; under `make test` (MORPHO_REQUIRE_FARM=1, as in CI, which installs
    slurm-wlm and munge) a missing scheduler fails them. A cluster that does not start fails."""
    missing = [name for name in SLURM_TOOLS
               if shutil.which(name) is None and not os.path.exists(os.path.join("/usr/sbin", name))]
    if missing:
        message = (f"Slurm is not installed here (no {', '.join(missing)}): the farm tests run a real "
                   "scheduler; scripts/install_deps.sh installs slurm-wlm and munge")
        if os.environ.get("MORPHO_REQUIRE_FARM") == "1":
            pytest.fail(message)
        pytest.skip(message)
    started = cluster_command("up")
    assert started.returncode == 0, f"the test cluster did not start:\n{started.stdout}{started.stderr}"
    conf = str(CLUSTER_DIR / "slurm.conf")
    env = dict(os.environ, SLURM_CONF=conf)
    stale = subprocess.run(["squeue", "-h", "-o", "%A"], capture_output=True, text=True, env=env).stdout.split()
    if stale:   # left by an interrupted run
        subprocess.run(["scancel", *stale], env=env)
    yield conf
    stopped = cluster_command("down")
    assert stopped.returncode == 0, stopped.stdout + stopped.stderr


@pytest.fixture(scope="session")
def scene_blend(tmp_path_factory, built_farm_addon):
    directory = tmp_path_factory.mktemp("farm_scene")
    path = directory / "beetle.blend"
    run = harness.run_blender(["--python-exit-code", "1", "--python", HERE / "scripts" / "farm_scene.py", "--",
                               path, WIDTH, HEIGHT, SAMPLES])
    run.assert_clean()
    assert path.exists(), run.output
    return path


@pytest.fixture(scope="session")
def local_frames(scene_blend, tmp_path_factory):
    """Frames 1-3 rendered here by one `blender -b ... -a` (2 threads, one process for all
    frames): {frame: (image, spectral EXR)}, 32-bit float multilayer EXR like the farm's."""
    directory = tmp_path_factory.mktemp("local")
    setup = directory / "setup.py"
    setup.write_text("import bpy\n"
                     "scene = bpy.context.scene\n"
                     "scene.render.image_settings.file_format = 'OPEN_EXR_MULTILAYER'\n"
                     "scene.render.image_settings.color_depth = '32'\n"
                     "scene.render.image_settings.exr_codec = 'ZIP'\n"
                     f"scene.morpho.spectral_exr = {str(directory / 'spectral_####')!r}\n")
    run = harness.run_blender(["--addons", "morpho", scene_blend, "--python", setup, "-E", "MORPHO",
                               "-o", directory / "shot_####", "-F", "OPEN_EXR_MULTILAYER", "-t", "2",
                               "-s", "1", "-e", "3", "-a"])
    run.assert_clean()
    frames = {frame: (directory / f"shot_{frame:04d}.exr", directory / f"spectral_{frame:04d}.exr")
              for frame in (1, 2, 3)}
    for image, spectral in frames.values():
        assert image.exists() and spectral.exists(), run.output
    return frames


@pytest.fixture(scope="session")
def built_farm_addon():
    if not ADDON_ZIP.exists():
        pytest.fail(f"no {ADDON_ZIP}: run 'make build'")
    stale = harness.stale_addon_files()
    if stale:
        pytest.fail("the packaged add-on is older than the source (run 'make build'): " + ", ".join(stale[:5]))
    return ADDON_ZIP


