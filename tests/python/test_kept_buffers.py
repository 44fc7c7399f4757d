"""The frame and pass buffers a render frees are kept for the next render of the same size
(core/base/pixel_buffer.h): the core says how much it keeps and gives it back on request, and
the add-on gives it back after each final render unless Persistent Data is on."""
import pathlib
import sys
from types import SimpleNamespace

import pytest

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[2] / "python_addon"))
from morpho.engine import session as session_module  # noqa: E402
from render_scenes import gold_bug_scene  # noqa: E402

morpho_core = pytest.importorskip("morpho_core")

# Frame-sized at 256x256: every film and pass buffer is above the 512 KiB the cache keeps.
SETTINGS = {"samples": 1, "threads": 1, "passes": ["Normal", "CryptoObject", "DiffDir", "GlossCol"], "hybrid_passes": True}


def render_and_drop(scene):
    result = scene.render(SETTINGS)
    size = result["combined"].nbytes
    del result  # its images were the render's buffers: freed, so kept
    return size


@pytest.fixture
def limit():
    previous = morpho_core.set_kept_buffer_limit(512 << 20)
    yield
    morpho_core.set_kept_buffer_limit(previous)
    morpho_core.release_kept_buffers()


def test_a_render_keeps_its_freed_buffers_until_they_are_released(limit):
    scene = gold_bug_scene(256, 256)
    morpho_core.release_kept_buffers()
    assert morpho_core.kept_buffer_bytes() == 0
    combined_bytes = render_and_drop(scene)
    kept = morpho_core.kept_buffer_bytes()
    # The films, the pass buffers and the resolved images: many frames' worth.
    assert kept >= 4 * combined_bytes
    render_and_drop(scene)  # the same size again: takes the kept blocks, gives them back
    assert morpho_core.kept_buffer_bytes() == kept
    morpho_core.release_kept_buffers()
    assert morpho_core.kept_buffer_bytes() == 0


def test_the_limit_bounds_what_is_kept(limit):
    scene = gold_bug_scene(256, 256)
    morpho_core.release_kept_buffers()
    assert morpho_core.set_kept_buffer_limit(0) == 512 << 20
    render_and_drop(scene)
    assert morpho_core.kept_buffer_bytes() == 0
    morpho_core.set_kept_buffer_limit(4 << 20)
    render_and_drop(scene)
    assert 0 < morpho_core.kept_buffer_bytes() <= 4 << 20


@pytest.mark.parametrize("persistent", [False, True])
def test_a_final_render_gives_its_buffers_back_unless_persistent_data_is_on(limit, monkeypatch, persistent):
    monkeypatch.setattr(session_module, "load_core", lambda: morpho_core)
    render_and_drop(gold_bug_scene(256, 256))
    kept = morpho_core.kept_buffer_bytes()
    assert kept > 0
    render_session = session_module.RenderSession.__new__(session_module.RenderSession)
    render_session.depsgraph = SimpleNamespace(scene=SimpleNamespace(render=SimpleNamespace(use_persistent_data=persistent)))
    render_session._release_kept_buffers()
    assert morpho_core.kept_buffer_bytes() == (kept if persistent else 0)


# Every data, Cryptomatte and light pass (bench/passes_overhead.py's set), RGB mode so the
# Combined film allocates nothing more with passes than without.
EVERY_PASS = ["Depth", "Mist", "Position", "Normal", "Vector", "UV", "IndexOB", "IndexMA", "CryptoObject",
              "CryptoMaterial", "CryptoAsset", "DiffDir", "DiffInd", "DiffCol", "GlossDir", "GlossInd", "GlossCol",
              "TransDir", "TransInd", "TransCol", "Emit", "Env", "AO"]
HUGE_PAGE = 2 << 20


def test_the_passes_fault_their_own_bytes_not_a_huge_page_each(limit):
    # core/render/pass_pixels.h: the passes' buffers are ranges of one block, so a render with
    # every pass takes (and frees, for the next render) their bytes rounded up once to a 2 MiB
    # huge page, plus the two per-pixel sample counts. A buffer of its own per pass was rounded
    # up each: at 384x384 a 1-channel pass (0.59 MB) took 2 MiB, a 4-channel Cryptomatte level
    # (2.36 MB) 4 MiB, 78 MiB for these 52.5 MB of passes.
    scene = gold_bug_scene(384, 384)
    base = {"samples": 1, "threads": 1, "mode": "rgb"}
    del scene.render(base)["combined"]  # the Combined film's buffers are kept now
    morpho_core.release_kept_buffers()
    del scene.render(base)["combined"]
    before = morpho_core.kept_buffer_bytes()
    result = scene.render(dict(base, passes=EVERY_PASS, cryptomatte_levels=6))
    passes = result["passes"]
    pass_bytes = sum(a.nbytes for a in passes.values())
    assert len(passes) == 11 + 12 + 2 * 3  # the Cryptomatte types at 3 levels each
    del result, passes
    growth = morpho_core.kept_buffer_bytes() - before
    counts = 2 * HUGE_PAGE  # samples per pixel, samples that hit (Vector): 0.59 MB each
    assert pass_bytes <= growth <= pass_bytes + 128 * 29 + HUGE_PAGE + counts, (growth, pass_bytes)  # 2 lines a level


@pytest.mark.parametrize("arrays", ["numpy", "memoryview"])
def test_a_pass_kept_alone_keeps_its_pixels_when_the_others_are_freed(limit, arrays):
    # The passes share one block: an array kept after the rest of the result is dropped must keep
    # that block, or the next render (which takes a freed block of that size) would overwrite it.
    import numpy as np

    scene = gold_bug_scene(256, 256)
    settings = {"samples": 2, "threads": 1, "passes": ["Normal", "CryptoObject", "DiffDir", "GlossCol"],
                "cryptomatte_levels": 2, "hybrid_passes": True}
    first = scene.render(settings, arrays=arrays)
    normal = first["passes"]["Normal"]
    diff_dir = first["passes"]["DiffDir"]
    expected_normal, expected_dir = np.array(normal, copy=True), np.array(diff_dir, copy=True)
    assert np.abs(expected_normal).max() > 0.5 and expected_dir.max() > 0.0
    del first
    other = scene.render(dict(settings, seed=7, passes=["Normal", "CryptoObject", "DiffDir", "GlossCol"]), arrays=arrays)
    assert not np.array_equal(np.asarray(other["passes"]["DiffDir"]), expected_dir)  # another render's pixels
    np.testing.assert_array_equal(np.asarray(normal), expected_normal)
    np.testing.assert_array_equal(np.asarray(diff_dir), expected_dir)
