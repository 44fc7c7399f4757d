"""One render of bench/passes_overhead.py's scenes with one group of passes, small enough for
callgrind (never a CI test): the instructions of a pass group are this script's count under
`valgrind --tool=callgrind` minus the count of the same build with `none`.

    PYTHONPATH=build/python valgrind --tool=callgrind /usr/bin/python3 bench/passes_callgrind.py GROUP [cornell] [SIZE SPP]

GROUP: none, all (every pass, Cryptomatte 6 levels, hybrid parts: passes_ab.py's `light`), dirind,
col, ao, emitenv, data, crypto, lightnoao (every light pass but AO, with the hybrid
parts), hybrid (Combined's hybrid parts alone). Gold bug 96x96 (Cornell box 64x64), 8 spp, hybrid, one thread, after a
1-spp render without passes (the warm-up every configuration shares).
"""
import pathlib
import sys

ROOT = pathlib.Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests" / "python"))
sys.path.insert(0, str(ROOT / "bench"))
from passes_overhead import ALL_PASSES, LIGHT_PASSES  # noqa: E402
from render_scenes import box_room, gold_bug_scene  # noqa: E402

DIRECT_INDIRECT = ["DiffDir", "DiffInd", "GlossDir", "GlossInd", "TransDir", "TransInd"]
DATA = ["Depth", "Mist", "Position", "Normal", "Vector", "UV", "IndexOB", "IndexMA"]


def main():
    group = sys.argv[1]
    args = sys.argv[2:]
    cornell = bool(args) and args[0] == "cornell"
    if cornell:
        args = args[1:]
    size, spp = (int(args[0]), int(args[1])) if len(args) == 2 else ((64 if cornell else 96), 8)
    scene = box_room(size) if cornell else gold_bug_scene(size, size)
    base = {"samples": spp, "mode": "hybrid", "hybrid_passes": False, "threads": 1}
    groups = {
        "none": base,
        "all": dict(base, passes=ALL_PASSES + LIGHT_PASSES, cryptomatte_levels=6, hybrid_passes=True),
        "dirind": dict(base, passes=DIRECT_INDIRECT),
        "col": dict(base, passes=["DiffCol", "GlossCol", "TransCol"]),
        "ao": dict(base, passes=["AO"]),
        "emitenv": dict(base, passes=["Emit", "Env"]),
        "data": dict(base, passes=DATA),
        "crypto": dict(base, passes=["CryptoObject", "CryptoMaterial", "CryptoAsset"], cryptomatte_levels=6),
        "lightnoao": dict(base, passes=[p for p in LIGHT_PASSES if p != "AO"], hybrid_passes=True),
        "hybrid": dict(base, hybrid_passes=True),
    }
    scene.render(dict(base, samples=1))
    scene.render(groups[group])


if __name__ == "__main__":
    main()
