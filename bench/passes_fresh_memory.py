"""The fresh memory of a process's first render with every pass (never a CI test): RSS, transparent huge
pages (/proc/self/smaps_rollup) and minor faults before and after one 1-spp render with bench/passes_overhead.py's
passes, after a 1-spp render without passes (its film buffers are kept then, core/base/pixel_buffer.h).

    PYTHONPATH=DIR /usr/bin/python3 bench/passes_fresh_memory.py [cornell]

Gold bug 384x384 (Cornell box 256x256), hybrid, one thread: the floor configuration of passes_ab.py.
"""
import os
import pathlib
import resource
import sys

ROOT = pathlib.Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests" / "python"))
sys.path.insert(0, str(ROOT / "bench"))
from passes_overhead import ALL_PASSES, LIGHT_PASSES  # noqa: E402
from render_scenes import box_room, gold_bug_scene  # noqa: E402


def memory_kb():
    fields = {}
    with open("/proc/self/smaps_rollup") as f:
        for line in f:
            if line.startswith(("Rss:", "AnonHugePages:")):
                key, value = line.split(":")
                fields[key] = int(value.split()[0])
    return fields


def main():
    cornell = len(sys.argv) > 1 and sys.argv[1] == "cornell"
    scene = box_room(256) if cornell else gold_bug_scene(384, 384)
    base = {"samples": 1, "mode": "hybrid", "hybrid_passes": False, "threads": 1}
    scene.render(base)
    before, faults, times = memory_kb(), resource.getrusage(resource.RUSAGE_SELF).ru_minflt, os.times()
    scene.render(dict(base, passes=ALL_PASSES + LIGHT_PASSES, cryptomatte_levels=6, hybrid_passes=True))
    after, end = memory_kb(), os.times()
    print(f"{'cornell' if cornell else 'gold'}: RSS +{after['Rss'] - before['Rss']} kB, huge pages "
          f"+{after['AnonHugePages'] - before['AnonHugePages']} kB, minor faults "
          f"{resource.getrusage(resource.RUSAGE_SELF).ru_minflt - faults}, system time {end.system - times.system:.2f} s")


if __name__ == "__main__":
    main()
