"""The fuzz cases: malformed scenes, dicts, arrays, CSV files, API arguments and callback misuse,
each generated from (seed, index) alone, so that a failing case is rebuilt by its number.

A case says what it expects: "reject" (an exception of an allowed type whose message names the
offending key or argument, one of `tokens`), "accept" (no exception; a render must be finite and
every dropped or clamped sample announced in its warnings) or "either" (the input is odd but may be
valid: whichever happens must follow the rule that applies). The worker (fuzz.py) checks these;
crashes and hangs are caught by the driver, which runs the worker in a subprocess.

One module per kind of input: values (odd numbers, strings, matrices), scenes (the valid base
scenes), dicts (descriptions and spectra), arrays, files (CSV), api, callbacks, extreme (extreme,
motion, lens and valid scenes); this file registers them as weighted categories.
"""

import random
import tempfile

from .api import api_case
from .arrays import array_case, instance_case, mutation_after_add_case
from .callbacks import callback_case
from .case import Case
from .dicts import dict_case, spectrum_case
from .extreme import extreme_case, lens_case, motion_case, valid_case
from .files import csv_case


__all__ = ["Case", "CATEGORIES", "make_case", "scratch_directory"]

CATEGORIES = [
    ("settings", 10, lambda rng, d: dict_case(rng, "settings")),
    ("camera", 8, lambda rng, d: dict_case(rng, "camera")),
    ("lights", 8, lambda rng, d: dict_case(rng, "lights")),
    ("world", 5, lambda rng, d: dict_case(rng, "world")),
    ("materials", 14, lambda rng, d: dict_case(rng, "materials")),
    ("spectrum", 10, lambda rng, d: spectrum_case(rng)),
    ("array", 8, lambda rng, d: array_case(rng)),
    ("array_after", 2, lambda rng, d: mutation_after_add_case(rng)),
    ("instance", 6, lambda rng, d: instance_case(rng)),
    ("motion", 6, lambda rng, d: motion_case(rng)),
    ("lens", 5, lambda rng, d: lens_case(rng)),
    ("csv", 6, csv_case),
    ("api", 14, lambda rng, d: api_case(rng)),
    ("callback", 3, lambda rng, d: callback_case(rng)),
    ("extreme", 4, lambda rng, d: extreme_case(rng)),
    ("valid", 2, lambda rng, d: valid_case(rng)),
]


def make_case(seed, index, directory):
    """Case number `index` of the fuzz run `seed` (deterministic)."""
    rng = random.Random(f"{seed}:{index}")
    total = sum(weight for _, weight, _ in CATEGORIES)
    # Cycle through the categories first so that every short run covers each of them.
    if index < len(CATEGORIES):
        name, _, make = CATEGORIES[index]
    else:
        pick = rng.uniform(0, total)
        for name, weight, make in CATEGORIES:
            pick -= weight
            if pick <= 0:
                break
    case = make(rng, directory)
    case.name = f"#{index} [{name}] {case.name}"
    return case


def scratch_directory():
    return tempfile.mkdtemp(prefix="morpho_fuzz_")
