"""Where a textured figure's extra render time goes (never a CI pass/fail): its dump rendered in
hybrid mode with the path integrator as it is, and with one textured part taken away at a time
(the HDR world replaced by a constant colour, the alpha cut-outs, the normal map), beside its
untextured figure; all interleaved, median CPU seconds (user + system of this process).

    /usr/bin/python3 bench/textured_cost.py [--scene fig2a_textured] [--samples 4] [--runs 3]

The dumps are bench/table1.py's (<work-dir>/dumps/<scene>.npz and the untextured figure's),
made by it when missing.
"""
import argparse
import copy
import pathlib
import sys

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))

import bench_harness as harness  # noqa: E402
import scene_io  # noqa: E402
import table1  # noqa: E402


def without_hdr(data):
    data.world = {"color": [0.45, 0.5, 0.6], "strength": 1.0}


def without_alpha(data):
    for material in data.materials.values():
        material["elements"] = [e for e in material["elements"] if e["type"] != "transparent"]


def without_normal_map(data):
    for material in data.materials.values():
        material.pop("normal", None)


VARIANTS = {"as built": None, "no HDR (constant world)": without_hdr, "no alpha cut-outs": without_alpha,
            "no normal map": without_normal_map}


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--scene", default="fig2a_textured", choices=sorted(table1.TEXTURED))
    parser.add_argument("--samples", type=int, default=4)
    parser.add_argument("--runs", type=int, default=3)
    parser.add_argument("--scenes-dir", default=str(harness.BUILD_DIR / "scenes"))
    parser.add_argument("--work-dir", default=str(harness.BUILD_DIR / "bench"))
    args = parser.parse_args()
    sys.path.insert(0, str(harness.BUILD_DIR / "python"))
    import morpho_core

    untextured = table1.TEXTURED[args.scene]
    table1.ensure_scenes(args.scenes_dir, [args.scene, untextured])
    dumps = {}
    for scene in (args.scene, untextured):
        npz = pathlib.Path(args.work_dir) / "dumps" / f"{scene}.npz"
        if not npz.exists():
            harness.dump_scene(table1.blend_path(args.scenes_dir, scene, True), npz)
        dumps[scene] = scene_io.load_scene_data(npz)[0]
    datas = {}
    for label, change in VARIANTS.items():
        datas[label] = copy.deepcopy(dumps[args.scene])
        if change is not None:
            change(datas[label])
    datas[f"untextured {untextured}"] = dumps[untextured]
    jobs = list(datas)
    load_before = harness.load_average()
    cpu = {label: [] for label in jobs}
    setup = {label: [] for label in jobs}

    def measure(label):
        data = datas[label]
        return harness.time_core_render(morpho_core, data, harness.core_settings(
            data, "hybrid", samples=args.samples, integrator="path"))

    def keep(index, run, result):
        cpu[jobs[index]].append(result["cpu_seconds"])
        setup[jobs[index]].append(result["phases"]["setup"])

    harness.interleaved(jobs, args.runs, measure, keep)
    reference = harness.median(cpu[f"untextured {untextured}"])
    print(f"{args.scene}, hybrid, path integrator, {args.samples} spp, median of {args.runs} interleaved runs; "
          f"load average {load_before[0]:.2f} before, {harness.load_average()[0]:.2f} after (1-minute)\n")
    print("| render | CPU s | x untextured | setup (world map), wall s |\n|---|---|---|---|")
    for label in jobs:
        seconds = harness.median(cpu[label])
        print(f"| {label} | {seconds:.2f} | {seconds / reference:.2f} | {harness.median(setup[label]):.2f} |")


if __name__ == "__main__":
    main()
