"""A split frame's merge alone (docs/FARM.md "Measured costs"): the CPU seconds of `morpho-farm
merge` of the 4K frame's 16 tiles at 1 spp (the tiles' passes read, pasted into the EXR's ZIP
chunks and written as Blender writes the multilayer EXR), for this build and a baseline build,
interleaved run by run, each on a job of its own (its own morpho_farm and add-on); then the two
merged files compared byte for byte.

    /usr/bin/python3 bench/farm_merge_cost.py --baseline-farm BASE/farm/morpho-farm
        --baseline-addon BASE/morpho_addon.zip [--runs 5]

Each job is a `morpho-farm submit --dry-run --keep-tiles` of build/farm-bench/scenes/fig1_4k.blend
(bench/farm_bench.py makes it) whose export and 16 tiles are run once outside Slurm; then its
merge batch script (`sh merge.sbatch 1`, as Slurm runs it) is run --runs times, alternating the
builds. CPU: getrusage of the children (the script's shell, the task process and the merge it
forks), user + sys. The files differ only in their Date and RenderTime (the tiles' seconds)
header values where the builds' merges are the same.
"""
import argparse
import os
import pathlib
import resource
import shutil
import statistics
import subprocess
import sys
import tempfile

ROOT = pathlib.Path(__file__).resolve().parents[1]
SCENE = ROOT / "build" / "farm-bench" / "scenes" / "fig1_4k.blend"


def children_cpu():
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    return usage.ru_utime + usage.ru_stime


def prepare(name, farm, addon, root):
    """A dry-run job of the 4K frame in 4x4 tiles at 1 spp, its export and tiles done."""
    job = root / name
    subprocess.run([sys.executable, str(farm), "submit", "--blend", str(SCENE), "--frames", "1", "--tiles", "4x4",
                    "--samples", "1", "--output", str(root / f"{name}_out" / "f_####"), "--addon", str(addon),
                    "--job-dir", str(job), "--dry-run", "--keep-tiles"], check=True, stdout=subprocess.DEVNULL)
    for index in range(17):    # the export, then the 16 tiles
        subprocess.run([sys.executable, str(job / "tool" / "morpho-farm"), "task", str(job), str(index)], check=True,
                       stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    return job


def header_attributes(data):
    """[(name, start, end of its value)] of an OpenEXR file's (single-part) header."""
    attributes, at = [], 8            # after the magic number and the version field
    while data[at] != 0:
        name_end = data.index(b"\x00", at)
        type_end = data.index(b"\x00", name_end + 1)
        size = int.from_bytes(data[type_end + 1:type_end + 5], "little")
        attributes.append((data[at:name_end].decode("latin-1"), type_end + 5, type_end + 5 + size))
        at = type_end + 5 + size
    return attributes, at


def differing_fields(a, b):
    """The header attributes whose values differ, or ["pixels"] where the rest does."""
    attributes, end = header_attributes(a)
    names = []
    for offset in (i for i, (x, y) in enumerate(zip(a, b)) if x != y):
        name = next((n for n, start, stop in attributes if start <= offset < stop), "pixels" if offset > end else "?")
        if name not in names:
            names.append(name)
    return names


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--runs", type=int, default=5)
    parser.add_argument("--farm", default=str(ROOT / "farm" / "morpho-farm"))
    parser.add_argument("--addon", default=str(ROOT / "build" / "morpho_addon.zip"))
    parser.add_argument("--baseline-farm", required=True)
    parser.add_argument("--baseline-addon", required=True)
    args = parser.parse_args()
    if not SCENE.exists():
        sys.path.insert(0, str(ROOT / "bench"))
        import farm_bench
        farm_bench.make_scenes()
    root = pathlib.Path(tempfile.mkdtemp(prefix="farm-merge-"))
    try:
        jobs = {name: prepare(name, farm, addon, root)
                for name, farm, addon in (("this", args.farm, args.addon),
                                          ("baseline", args.baseline_farm, args.baseline_addon))}
        load_before = os.getloadavg()[0]
        cpu = {name: [] for name in jobs}
        for run in range(args.runs):
            for name, job in (list(jobs.items()) if run % 2 == 0 else list(jobs.items())[::-1]):
                before = children_cpu()
                subprocess.run(["/bin/sh", str(job / "merge.sbatch"), "1"], check=True, stdout=subprocess.DEVNULL,
                               stderr=subprocess.DEVNULL)
                cpu[name].append(children_cpu() - before)
        load_after = os.getloadavg()[0]
        this, baseline = (next((root / f"{name}_out").glob("*.exr")).read_bytes() for name in ("this", "baseline"))
    finally:
        shutil.rmtree(root, ignore_errors=True)
    for name, values in cpu.items():
        print(f"{name:9s} merge CPU s: median {statistics.median(values):.3f}  (runs: "
              f"{', '.join(f'{v:.3f}' for v in values)})")
    print(f"this / baseline: {statistics.median(cpu['this']) / statistics.median(cpu['baseline']):.3f}")
    if len(this) != len(baseline):
        print(f"the merged files differ in size: {len(this)} and {len(baseline)} bytes")
    else:
        print(f"merged files: {len(this)} bytes each, differing only in the header values of "
              f"{differing_fields(this, baseline) or 'nothing'}")
    print(f"load average before / after: {load_before:.1f} / {load_after:.1f}")


if __name__ == "__main__":
    main()
