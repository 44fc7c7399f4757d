"""The fast subset of the fuzzer (tests/fuzz/fuzz.py) that `make test` runs: the first cases of
seed 1, every category among them, each case in a worker subprocess. `make fuzz` runs 10,000."""
import os
import pathlib
import sys

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
import fuzz  # noqa: E402

SUBSET_CASES = int(os.environ.get("MORPHO_FUZZ_SUBSET", "2500"))


def test_fuzz_subset_has_no_crash_hang_or_broken_rule():
    summary = fuzz.run_fuzz(cases=SUBSET_CASES, seed=1, jobs=2, log=print)
    failures = "\n".join(f"#{f['index']} {f['status']}: {f.get('name')}: {' / '.join(f.get('problems', []))[:600]}"
                         for f in summary["failures"][:20])
    print(f"fuzz subset: {summary['cases']} cases in {summary['seconds']:.0f} s")
    assert summary["cases"] == SUBSET_CASES
    assert not summary["failures"], f"rerun one with: tests/fuzz/fuzz.py --only N\n{failures}"
    # Every category ran, and each both accepted and rejected something (the cases reach the core).
    categories = summary["by_category"]
    assert len(categories) >= 13, categories
    for name, tally in categories.items():
        if name not in ("valid", "extreme", "callback"):
            assert tally["rejected"] > 0, (name, tally)
        if name != "csv":
            assert tally["accepted"] > 0 or name in ("callback",), (name, tally)
