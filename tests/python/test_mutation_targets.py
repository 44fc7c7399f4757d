"""`make test-mutations` stays runnable as the code moves: every addon/cpp mutation's patch must
find its line exactly once in today's sources (a refactor that moves the line would otherwise turn
the mutation into an error, or, worse, let it patch nothing), and every test file it names exists.
The mutation run itself is a bench (docs/TESTING.md); this check is cheap enough for CI."""
import importlib.util
import pathlib

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
spec = importlib.util.spec_from_file_location("mutation_run", ROOT / "tests" / "mutations" / "run.py")
mutation_run = importlib.util.module_from_spec(spec)
spec.loader.exec_module(mutation_run)

PATCHED = [m for m in mutation_run.MUTATIONS if m.patch]


def test_there_are_source_mutations_to_check():
    assert len(PATCHED) >= 10


@pytest.mark.parametrize("mutation", PATCHED, ids=lambda m: m.name)
def test_each_patch_finds_its_line_once(mutation):
    path, old, new = mutation.patch
    text = (ROOT / path).read_text()
    assert text.count(old) == 1, f"{mutation.name}: {path} holds {text.count(old)} copies of {old!r}"
    assert old != new


@pytest.mark.parametrize("mutation", mutation_run.MUTATIONS, ids=lambda m: m.name)
def test_each_named_test_file_exists(mutation):
    for test in mutation.tests:
        assert (ROOT / str(test).split("::")[0]).exists(), f"{mutation.name}: {test} does not exist"
