"""Process CPU seconds of a textured figure's render for several builds, interleaved (never a CI
test): the textures owner's A/B for image-table and world-map changes.

    /usr/bin/python3 bench/ab_textured_builds.py SAMPLES RUNS SCENE BUILD_A/python BUILD_B/python ...

SCENE is a dump of bench/table1.py's work dir (build/bench/dumps/SCENE.npz, e.g. fig2a_textured;
bench/textured_cost.py makes it). Each run renders it once per build, each in a fresh process
(module and OIIO plugin from that build's python folder), hybrid mode, path integrator, the dump's
own settings; reports the medians of the whole process CPU seconds of scene build + render, B / A,
and the wall seconds of the render's setup (the world map).
"""
import json
import os
import pathlib
import statistics
import subprocess
import sys

BENCH = pathlib.Path(__file__).resolve().parent
DUMPS = BENCH.parent / "build" / "bench" / "dumps"
CHILD = r'''
import json, pathlib, sys
sys.path.insert(0, sys.argv[4]); sys.path.insert(0, sys.argv[2])
import bench_harness as harness, morpho_core, scene_io
data = scene_io.load_scene_data(pathlib.Path(sys.argv[3]))[0]
settings = harness.core_settings(data, "hybrid", samples=int(sys.argv[1]), integrator="path")
_, result = harness.time_core_render(morpho_core, data, settings)
print(json.dumps({"cpu": result["cpu_seconds"], "setup": result["phases"]["setup"]}))
'''


def main():
    samples, runs, scene, builds = sys.argv[1], int(sys.argv[2]), sys.argv[3], sys.argv[4:]
    dump = pathlib.Path(os.environ.get("MORPHO_DUMPS", DUMPS)) / f"{scene}.npz"
    env = {k: v for k, v in os.environ.items() if k != "MORPHO_OIIO_PLUGIN"}  # each build's own plugin
    results = {b: [] for b in builds}
    loads = [os.getloadavg()[0]]
    for _ in range(runs):
        for build in builds:
            out = subprocess.run([sys.executable, "-c", CHILD, samples, build, str(dump), str(BENCH)], env=env,
                                 capture_output=True, text=True, check=True).stdout
            results[build].append(json.loads(out.strip().splitlines()[-1]))
        loads.append(os.getloadavg()[0])
    print(f"{scene}, {samples} spp, {runs} interleaved runs; load average (1 min) {min(loads):.1f}-{max(loads):.1f}")
    base = statistics.median(r["cpu"] for r in results[builds[0]])
    for build in builds:
        cpu = statistics.median(r["cpu"] for r in results[build])
        setup = statistics.median(r["setup"] for r in results[build])
        print(f"{build}: CPU {cpu:.3f} s (x{cpu / base:.3f}), setup wall {setup:.3f} s, runs {[round(r['cpu'], 2) for r in results[build]]}")


if __name__ == "__main__":
    main()
