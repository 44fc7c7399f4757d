"""Process CPU seconds of Fig. 2a's render for two builds, interleaved (never a CI test).

    /usr/bin/python3 bench/ab_render_cpu.py BUILD_A/python BUILD_B/python [size] [samples] [rounds] [fig2a|dense|box|gold]

Each round renders, in a fresh process per build (order alternating), the Fig. 2a dump
(build/bench/dumps/fig2a.npz) three times with threads=1 and records time.process_time() around
Scene.render. "dense", "box" and "gold" render bench_path_rays.py's scenes of those names instead (the
dense room: 1.1 M small triangles; the box room; the gold bug). On a shared, oversubscribed machine CPU time says what a change saved; wall time
mostly says what the other processes did. Prints the medians and B / A.
"""
import json
import pathlib
import statistics
import subprocess
import sys

BENCH = pathlib.Path(__file__).resolve().parent
CHILD = r'''
import json, sys, time
sys.path.insert(0, sys.argv[5]); sys.path.insert(0, sys.argv[1])
import morpho_core, scene_io
size, samples, renders = int(sys.argv[2]), int(sys.argv[3]), int(sys.argv[4])
if sys.argv[7] != "fig2a":
    import bench_path_rays
    scene, settings = bench_path_rays.SCENES[sys.argv[7]][1](size)
else:
    data = scene_io.with_resolution(scene_io.load_scene_data(sys.argv[6])[0], size, size)
    settings = dict(data.settings)
    settings.pop("spectral_exr", None)
    scene = scene_io.build_core_scene(morpho_core, data)
settings.update(samples=samples, threads=1)
scene.render(dict(settings, samples=1))  # BVH and tables outside the timing
out = []
for _ in range(renders):
    cpu, wall = time.process_time(), time.perf_counter()
    scene.render(settings)
    out.append((time.process_time() - cpu, time.perf_counter() - wall))
print(json.dumps(out))
'''


def main():
    builds = sys.argv[1:3]
    size, samples = sys.argv[3] if len(sys.argv) > 3 else "160", sys.argv[4] if len(sys.argv) > 4 else "8"
    rounds = int(sys.argv[5]) if len(sys.argv) > 5 else 6
    scene = sys.argv[6] if len(sys.argv) > 6 else "fig2a"
    dump = str(BENCH.parent / "build" / "bench" / "dumps" / "fig2a.npz")
    times = {b: [] for b in builds}
    for r in range(rounds):
        for b in builds if r % 2 == 0 else builds[::-1]:
            run = subprocess.run([sys.executable, "-c", CHILD, b, size, samples, "3", str(BENCH), dump, scene],
                                 capture_output=True, text=True, check=True)
            times[b] += json.loads(run.stdout)
    for b in builds:
        print(f"{b}: CPU median {statistics.median(c for c, _ in times[b]):.4f} s, "
              f"wall median {statistics.median(w for _, w in times[b]):.4f} s")
    a, b = (statistics.median(c for c, _ in times[x]) for x in builds)
    print(f"CPU B / A = {b / a:.3f}")


if __name__ == "__main__":
    main()
