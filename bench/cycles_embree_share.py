"""What share of Cycles' own render CPU is Embree, on bench_path_rays.py's box room (never a CI
test; the yardstick for issue 10's floor "path rays >= 60 % of the bare Embree rate").

Debian's Blender links libembree3.so as a shared library, so a sampling profiler splits Cycles'
CPU time into Embree's traversal and everything else (camera, shading, light sampling, film):

    BLENDER_USER_SCRIPTS=build/addon perf record -e cpu-clock -F 2000 -o cycles.data blender -b --factory-startup \
        --python bench/cycles_embree_share.py -- [size] [samples]
    perf script -i cycles.data -F tid,ip,dso | awk '{t[$1]++; n[$1" "$3]++} END {for (k in n) {split(k, a, " ");
        if (t[a[1]] > 500) printf "%s %.1f%%\n", k, 100 * n[k] / t[a[1]]}}' | sort

The second command gives each thread's split: Blender's main thread is start-up and Python; the
render threads (one per render with 1 thread) are Cycles' kernel (the `blender` binary), Embree
and libm. The scene is bench/cycles_cornell_check.py's Cornell box (build_box: Diffuse walls, a
GGX sphere of 48 x 24 segments, the area light, the emissive panel; camera and light as
tests/python/render_scenes.box_room), rendered twice with 1 thread at size x size pixels
(default 160) and `samples` samples (default 64), Morpho's default bounce limits (12 in all, 4
diffuse, 4 glossy), light threshold 0, no denoising or adaptive sampling.
"""
import os
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "bench"))
from cycles_cornell_check import build_box, kit  # noqa: E402

args = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
size = int(args[0]) if args else 160
samples = int(args[1]) if len(args) > 1 else 64
scene = build_box(size, size, sphere_segments=48, sphere_rings=24)  # box_room's sphere: 24 rings, 48 segments
# The bounce limits of Morpho's defaults (render_settings.h), which bench_path_rays.py's box room
# renders with: Cycles' defaults too (12 in all, 4 diffuse, 4 glossy).
kit.configure_cycles(scene, samples=samples, max_bounces=12)
c = scene.cycles
c.diffuse_bounces = c.glossy_bounces = 4
c.light_sampling_threshold = 0.0
c.blur_glossy = 0.0
scene.render.threads_mode = "FIXED"
scene.render.threads = 1
with tempfile.TemporaryDirectory() as out:
    for run in range(2):
        cpu, wall_start = time.process_time(), time.perf_counter()
        error = kit.render_exr(scene, os.path.join(out, "box.exr"))
        print(f"@@ cycles box {size}x{size} {samples} spp run {run}: CPU {time.process_time() - cpu:.3f} s, "
              f"wall {time.perf_counter() - wall_start:.3f} s, error {error}", flush=True)
