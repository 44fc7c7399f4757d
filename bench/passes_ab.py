"""Two builds of the module against each other on bench/passes_overhead.py's scene (never a CI test):
processes alternate A, B, A, B ... (ROUNDS each), each renders every configuration twice (CPU time).

    /usr/bin/python3 bench/passes_ab.py ROUNDS DIR_A DIR_B [none light exr data ao lightonly] [scene=cornell]

DIR_A / DIR_B hold a morpho_core module each (copies of build/python/). Prints medians and minima,
the ratios to the first configuration, and B/A per configuration. scene=cornell renders
render_scenes.box_room (a Cornell box: diffuse walls, an area light, a glossy sphere and an
emissive panel; longer paths than the gold bug's) at 256x256 instead of the gold bug at 384x384.
"""
import json
import pathlib
import statistics
import subprocess
import sys

ROOT = pathlib.Path(__file__).resolve().parents[1]
rounds = int(sys.argv[1]); dirs = sys.argv[2:4]
scene_name = next((a.split("=", 1)[1] for a in sys.argv[4:] if a.startswith("scene=")), "gold")
cfgs = [a for a in sys.argv[4:] if not a.startswith("scene=")] or ["none", "light"]
child = r'''
import sys, time, json
sys.path.insert(0, sys.argv[1] + "/tests/python"); sys.path.insert(0, sys.argv[1] + "/bench")
from render_scenes import gold_bug_scene, box_room
from passes_overhead import ALL_PASSES, LIGHT_PASSES
import tempfile, pathlib
scene = box_room(256) if sys.argv[2] == "cornell" else gold_bug_scene(384, 384)
base = {"samples": 16, "mode": "hybrid", "hybrid_passes": False, "threads": 1}
exr = str(pathlib.Path(tempfile.mkdtemp()) / "x.exr")
C = {"none": base,
     "light": dict(base, passes=ALL_PASSES + LIGHT_PASSES, cryptomatte_levels=6, hybrid_passes=True),
     "exr": dict(base, passes=ALL_PASSES + LIGHT_PASSES, cryptomatte_levels=6, hybrid_passes=True, spectral_exr=exr),
     "data": dict(base, passes=ALL_PASSES, cryptomatte_levels=6, hybrid_passes=True),
     "ao": dict(base, passes=["AO"]),
     "lightonly": dict(base, passes=LIGHT_PASSES)}
scene.render(dict(base, samples=1))
out = {}
for _ in range(2):
    for c in sys.argv[3:]:
        s = time.process_time(); scene.render(C[c]); out.setdefault(c, []).append(time.process_time() - s)
print(json.dumps(out))
'''
res = {}
for r in range(rounds):
    for v, d in zip("AB", dirs):
        o = subprocess.run(["/usr/bin/python3", "-c", child, str(ROOT), scene_name] + cfgs, env={"PYTHONPATH": d, "PATH": "/usr/bin:/bin"},
                           capture_output=True, text=True, check=True).stdout
        for c, ts in json.loads(o.strip().splitlines()[-1]).items():
            res.setdefault((v, c), []).extend(ts)
for v in "AB":
    ref = statistics.median(res[(v, cfgs[0])]); mref = min(res[(v, cfgs[0])])
    for c in cfgs:
        t = res[(v, c)]
        print(f"{v} {c:10s} median {statistics.median(t):.3f} x{statistics.median(t)/ref:.3f}  min {min(t):.3f} x{min(t)/mref:.3f}  n={len(t)}")
for c in cfgs:
    print(f"B/A {c:10s} median ratio {statistics.median(res[('B', c)])/statistics.median(res[('A', c)]):.3f}")
