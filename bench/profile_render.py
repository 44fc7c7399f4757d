"""Where a core render's CPU time goes: `perf record` attached to this process for exactly the
duration of the render(s), the samples grouped by what the code does (never a CI pass/fail).

    /usr/bin/python3 bench/profile_render.py build/bench/dumps/fig2a.npz --modes rgb hybrid spectral

Needs `perf` (linux-perf) with perf_event_paranoid <= 2 (cpu-clock sampling of one's own
process). Prints one table per mode: share of CPU samples per category, and the top symbols.
The module `make build` installs is stripped (pybind11 strips Release modules), which leaves
static functions unnamed; for names, profile a copy built with
`cmake -S . -B /tmp/morpho-prof -DCMAKE_BUILD_TYPE=Release -DCMAKE_STRIP=/bin/true` and
`cmake --build /tmp/morpho-prof --target morpho_core`, run with MORPHO_BUILD_DIR=/tmp/morpho-prof.
"""
import argparse
import os
import re
import signal
import subprocess
import sys
import tempfile
import time
from collections import Counter

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import bench_harness as harness  # noqa: E402
import scene_io  # noqa: E402

# (category, regular expression on "dso symbol"); the first match wins.
CATEGORIES = (
    ("Embree traversal", r"libembree"),
    ("kernel (page faults, scheduling)", r"\[kernel"),
    ("spectral: XYZ, products, coefficients", r"SpectralBasis|CompositeBasis|SpectralSample|SampledSpectrum|xyz_from"),
    ("spectral: thin film", r"ThinFilm|thin_film"),
    ("film: accumulate + resolve", r"Film::|spectral_exr|blocked_range<int>"),  # resolve's parallel_for over rows
    ("render loop (render_tile, with what it inlines)", r"render_tile"),
    ("shading: integrator, lights, BSDFs", r"Integrator|Light::|surface_point|ggx|fresnel|Material|reflectance"),
    ("camera rays, sample streams", r"Camera|SampleStream|PrimaryPacket|mix_bits|sample_"),
    ("Embree calls (wrapper)", r"EmbreeScene"),
    ("memory (malloc, memset, memcpy)", r"malloc|memset|memmove|memcpy|free|_int_"),
    ("TBB scheduling", r"libtbb"),
    ("libm calls (fmaf, sincosf, expf)", r"libm\."),
    ("morpho_core (unnamed)", r"morpho_core"),
)


def category(line):
    for name, pattern in CATEGORIES:
        if re.search(pattern, line):
            return name
    return "other"


def parse_report(text):
    """(category shares, top symbols) from `perf report --sort dso,symbol -g none --stdio`."""
    shares, symbols = Counter(), []
    for line in text.splitlines():
        match = re.match(r"\s*([\d.]+)%\s+(\S+)\s+\[[.k]\]\s+(.*?)\s*(?:-\s+-\s*)?$", line)
        if not match:
            continue
        percent, dso, symbol = float(match[1]), match[2], match[3].strip()
        shares[category(f"{dso} {symbol}")] += percent
        symbols.append((percent, dso, symbol))
    return shares, symbols


def profile(function, frequency=1999):
    """Runs function() under `perf record` of this process; returns (its result, report text)."""
    with tempfile.TemporaryDirectory() as tmp:
        data = os.path.join(tmp, "perf.data")
        perf = subprocess.Popen(["perf", "record", "-q", "-e", "cpu-clock", "-F", str(frequency), "-o", data,
                                 "-p", str(os.getpid())], stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
        time.sleep(0.5)  # perf attaches to every thread, including the ones started later
        try:
            result = function()
        finally:
            perf.send_signal(signal.SIGINT)
            perf.wait(timeout=60)
        report = subprocess.run(["perf", "report", "-i", data, "--no-children", "--sort", "dso,symbol", "-g", "none",
                                 "--stdio"], capture_output=True, text=True).stdout
    return result, report


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("dump", help="a scene dump (bench/scene_dump.py)")
    parser.add_argument("--modes", nargs="+", default=["rgb", "hybrid", "spectral"])
    parser.add_argument("--renders", type=int, default=2, help="renders per profile")
    parser.add_argument("--top", type=int, default=12)
    args = parser.parse_args()
    sys.path.insert(0, str(harness.BUILD_DIR / "python"))
    import morpho_core
    data, _ = scene_io.load_scene_data(args.dump)
    print(f"{args.dump}: load average {harness.load_average()[0]:.2f}, {harness.machine_description()}")
    for mode in args.modes:
        settings = harness.core_settings(data, mode)
        runs, report = profile(lambda: [harness.time_core_render(morpho_core, data, settings) for _ in range(args.renders)])
        shares, symbols = parse_report(report)
        stats = runs[-1][1]["stats"]
        print(f"\n{mode} ({stats['spectral']}): {', '.join(f'{s:.2f} s' for s, _ in runs)}; "
              f"spectral share {stats['spectral_share']:.3f}")
        for name, percent in shares.most_common():
            print(f"  {percent:5.1f}%  {name}")
        print("  top symbols:")
        for percent, dso, symbol in symbols[:args.top]:
            print(f"  {percent:5.1f}%  {symbol[:70]}  ({dso})")


if __name__ == "__main__":
    main()
