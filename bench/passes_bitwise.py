"""Every pass of two builds compared bit for bit (never a CI test): renders the gold bug 128x128 and
the Cornell box 64x64 at 4 spp in hybrid, rgb and spectral mode, hybrid parts on and off, every
data, Cryptomatte and light pass, and saves each output array; with two saved runs, compares them.

    PYTHONPATH=DIR /usr/bin/python3 bench/passes_bitwise.py save OUT.npz
    /usr/bin/python3 bench/passes_bitwise.py compare A.npz B.npz

compare prints how many arrays are bit-identical and, for each that is not, the largest difference
relative to the array's largest magnitude and the fraction of pixels that differ.
"""
import pathlib
import sys

import numpy as np

ROOT = pathlib.Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests" / "python"))
sys.path.insert(0, str(ROOT / "bench"))


def arrays_of(result, prefix, out):
    if isinstance(result, dict):
        for k, v in result.items():
            arrays_of(v, f"{prefix}/{k}", out)
    elif isinstance(result, (list, tuple)):
        for i, v in enumerate(result):
            arrays_of(v, f"{prefix}/{i}", out)
    elif isinstance(result, np.ndarray) and result.dtype.kind == "f":
        out[prefix] = result


def save(path):
    from passes_overhead import ALL_PASSES, LIGHT_PASSES
    from render_scenes import box_room, gold_bug_scene
    out = {}
    for name, scene in (("gold", gold_bug_scene(128, 128)), ("cornell", box_room(64))):
        for mode in ("hybrid", "rgb", "spectral"):
            for parts in (True, False):
                settings = {"samples": 4, "mode": mode, "threads": 1, "hybrid_passes": parts,
                            "passes": ALL_PASSES + LIGHT_PASSES, "cryptomatte_levels": 6}
                arrays_of(scene.render(settings), f"{name}/{mode}/{'parts' if parts else 'noparts'}", out)
    np.savez(path, **out)
    print(f"{len(out)} arrays -> {path}")


def compare(a_path, b_path):
    a, b = np.load(a_path), np.load(b_path)
    same, worst = 0, []
    for k in sorted(set(a.files) | set(b.files)):
        if k not in a.files or k not in b.files:
            print(f"only in one: {k}")
            continue
        x, y = a[k], b[k]
        if x.shape == y.shape and x.tobytes() == y.tobytes():
            same += 1
            continue
        scale = max(float(np.nanmax(np.abs(x))), 1e-30) if x.size else 1.0
        d = np.abs(x.astype(np.float64) - y.astype(np.float64))
        print(f"{k}: max diff {np.nanmax(d) / scale:.3g} of max |value|, {np.mean(d > 0):.2%} of values differ")
    print(f"{same} of {len(set(a.files) & set(b.files))} arrays bit-identical")


if __name__ == "__main__":
    if sys.argv[1] == "save":
        save(sys.argv[2])
    else:
        compare(sys.argv[2], sys.argv[3])
