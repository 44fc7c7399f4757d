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
