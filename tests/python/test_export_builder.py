"""Plain scene data -> morpho_core.Scene (engine/builder.py), and the core image -> Blender's
bottom-up rows (engine/result.py)."""
import pathlib
import sys

import numpy as np
import pytest

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[2] / "python_addon"))
from morpho.engine import result as result_writer  # noqa: E402
from morpho.engine.builder import build_scene  # noqa: E402
from morpho.engine.report import Reporter  # noqa: E402
from morpho.engine.session import summary_line  # noqa: E402
from morpho.export.scene_data import InstanceData, MeshData, SceneData  # noqa: E402

try:
    import morpho_core
    HAS_SCENE = hasattr(morpho_core, "Scene")
except ImportError:
    HAS_SCENE = False
needs_scene = pytest.mark.skipif(not HAS_SCENE, reason="morpho_core.Scene (the lead's render core "
                                 "binding, docs/ARCHITECTURE.md) is not built yet")


class RecordingScene:
    """Stands in for morpho_core.Scene to check what the builder passes (not how it renders)."""

    def __init__(self):
        self.calls = []

    def __getattr__(self, name):
        def record(*args, **kwargs):
            self.calls.append((name, args, kwargs))
            if name == "add_material":  # material ids 100, 101, ...
                return 99 + sum(call[0] == "add_material" for call in self.calls)
            return f"{name}#{len(self.calls)}"
        return record


class RecordingCore:
    def __init__(self):
        self.scene = RecordingScene()

    def Scene(self):  # noqa: N802 (mirrors the module's class name)
        return self.scene


def quad(name="quad", z=0.0):
    vertices = np.array([[-1, -1, z], [1, -1, z], [1, 1, z], [-1, 1, z]], dtype=np.float32)
    triangles = np.array([[0, 1, 2], [0, 2, 3]], dtype=np.uint32)
    return MeshData(name, vertices, triangles)


def simple_scene_data(width=8, height=6):
    data = SceneData()
    data.meshes["quad#0"] = quad()
    data.materials["Red"] = {"name": "Red", "elements": [
        {"type": "diffuse", "color": [0.8, 0.1, 0.1], "weight": 1.0}]}
    data.instances = [InstanceData("quad#0", np.eye(4), ["Red", None], object_id=3),
                      InstanceData("quad#0", np.eye(4), [None], object_id=4)]
    data.lights = [{"type": "SUN", "matrix": np.eye(4), "color": [1, 1, 1], "strength": 2.0,
                    "angle": 0.01}]
    data.world = {"color": [0.1, 0.1, 0.1], "strength": 1.0}
    camera = np.eye(4)
    camera[2, 3] = 5.0
    data.camera = {"type": "PERSP", "matrix": camera, "lens": 50.0, "sensor_width": 36.0,
                   "sensor_height": 24.0, "sensor_fit": "AUTO", "ortho_scale": 6.0, "shift_x": 0.0,
                   "shift_y": 0.0, "clip_start": 0.1, "clip_end": 100.0, "resolution_x": width,
                   "resolution_y": height, "resolution_percentage": 100, "pixel_aspect_x": 1.0,
                   "pixel_aspect_y": 1.0}
    data.settings = {"samples": 2, "max_depth": 2, "threads": 1, "transparent": False,
                     "tile_size": 32, "seed": 0}
    return data


def test_builder_adds_each_mesh_once_and_maps_material_slots():
    core = RecordingCore()
    build_scene(core, simple_scene_data())
    names = [name for name, _, _ in core.scene.calls]
    assert names.count("add_mesh") == 1 and names.count("add_instance") == 2
    assert names.count("add_material") == 1
    instances = [(args, kwargs) for name, args, kwargs in core.scene.calls if name == "add_instance"]
    assert instances[0][1]["materials"] == [100, -1] and instances[0][1]["object_id"] == 3
    assert instances[1][1]["materials"] == [-1]
    mesh_handle = instances[0][0][0]
    assert mesh_handle == instances[1][0][0] and mesh_handle.startswith("add_mesh")
    assert names[-2:] == ["set_world", "set_camera"]


@needs_scene
def test_builder_output_renders_in_the_real_core():
    data = simple_scene_data()
    scene = build_scene(morpho_core, data)
    calls = []
    output = scene.render(data.settings, progress=lambda done, total: calls.append((done, total)))
    image = output["combined"]
    assert image.shape == (6, 8, 4) and image.dtype == np.float32
    assert np.isfinite(image).all()
    assert calls and calls[-1][0] == calls[-1][1]
    assert not output["cancelled"]


@needs_scene
def test_cancel_callback_stops_the_real_core():
    data = simple_scene_data(2048, 2048)   # long enough for the core's 100 ms cancel polling
    data.settings["samples"] = 4
    progress = []
    output = build_scene(morpho_core, data).render(
        data.settings, progress=lambda done, total: progress.append((done, total)),
        cancel=lambda: True)
    assert output["cancelled"]
    done, total = progress[-1]
    assert done < total
    assert np.isfinite(output["combined"]).all()


@pytest.mark.parametrize("height", [1, 2, 3, 64, 129, 200])
def test_top_first_rows_are_flipped_in_place_for_blender(height):
    image = np.arange(height * 3 * 4, dtype=np.float32).reshape(height, 3, 4)
    expected = image[::-1].reshape(-1, 4).copy()
    rows, bad = result_writer.blender_rows(image, flip=True)
    assert bad == 0 and np.array_equal(rows, expected)
    assert np.shares_memory(rows, image)            # no frame-sized copy


def test_bottom_up_rows_are_written_as_they_come():
    image = np.arange(5 * 3 * 4, dtype=np.float32).reshape(5, 3, 4)
    rows, bad = result_writer.blender_rows(image)
    assert bad == 0 and np.array_equal(rows, image.reshape(-1, 4)) and np.shares_memory(rows, image)


def test_non_finite_values_are_zeroed_and_counted():
    image = np.ones((3, 2, 4), dtype=np.float32)
    image[0, :, 0] = 5.0                             # top row in a top-first image
    image[2, 1, 1] = np.nan
    image[1, 0, 2] = -np.inf
    rows, bad = result_writer.blender_rows(image, flip=True)
    assert bad == 2 and np.isfinite(rows).all()
    assert np.all(rows[4:, 0] == 5.0)                # Blender's last rows are the top
    assert rows[1, 1] == 0.0


def test_read_only_images_are_copied():
    image = np.zeros((2, 2, 4), dtype=np.float32)
    image[0] = 1.0
    image.flags.writeable = False
    rows, _ = result_writer.blender_rows(image, flip=True)
    assert np.all(rows[2:] == 1.0) and np.all(image[0] == 1.0)


class _Pass:
    def __init__(self, written, name):
        self.rect = type("Rect", (), {"foreach_set": lambda _, values: written.__setitem__(name, np.array(values))})()


def _recording_engine(written):
    class Result:
        layers = [type("Layer", (), {"passes": {name: _Pass(written, name) for name in (
            "Combined", "Morpho RGB Part", "Morpho Spectral Part", "Morpho Spectral Mask")}})]

    class Engine:
        def begin_result(self, x, y, w, h, layer=""):
            written["size"] = (x, y, w, h)
            written["layer"] = layer
            return Result()

        def end_result(self, result):
            written["ended"] = True

        def add_pass(self, name, channels, chan_id, layer=""):
            written.setdefault("added", []).append((name, channels, chan_id, layer))

    return Engine()


def test_write_passes_goes_through_begin_and_end_result():
    written = {}
    image = np.arange(2 * 3 * 4, dtype=np.float32).reshape(2, 3, 4)
    expected = image[::-1].reshape(-1, 4).copy()
    assert result_writer.write_passes(_recording_engine(written), {"Combined": image}, "Shadows", top_first=True) == 0
    assert written["size"] == (0, 0, 3, 2) and written["ended"] and written["layer"] == "Shadows"
    assert np.array_equal(written["Combined"], expected)


def test_hybrid_passes_of_an_rgb_only_render_are_the_image_and_zeros():
    combined = np.random.default_rng(1).random((4, 5, 4), dtype=np.float32)
    passes = result_writer.hybrid_passes({"combined": combined, "rgb_part": None, "spectral_part": None,
                                          "spectral_mask": None})
    assert np.array_equal(passes["Morpho RGB Part"], combined[..., :3])
    assert not passes["Morpho Spectral Part"].any() and passes["Morpho Spectral Mask"].shape == (4, 5, 1)
    written = {}
    engine = _recording_engine(written)
    result_writer.add_passes(engine, "L", (("Combined", "RGBA", "COLOR"),) + result_writer.HYBRID_PASSES)
    assert [a[:3] for a in written["added"]] == [(n, len(i), i) for n, i, _ in result_writer.HYBRID_PASSES]
    # Written top-first: every pass is flipped once, also the RGB part taken from Combined.
    result_writer.write_passes(engine, dict(passes, Combined=combined), "L", top_first=True)
    assert np.array_equal(written["Morpho RGB Part"], written["Combined"][:, :3])


def test_reporter_prefixes_and_reports_each_message_once():
    reports = []
    engine = type("Engine", (), {"report": lambda self, kind, text: reports.append((kind, text))})()
    reporter = Reporter(engine, echo=False)
    reporter.warning("dropped 2 triangles")
    reporter.warning("dropped 2 triangles")
    reporter.error("no camera")
    assert reports == [({"WARNING"}, "Morpho: dropped 2 triangles"), ({"ERROR"}, "Morpho: no camera")]
    assert reporter.errors == ["no camera"]


def test_summary_line_shows_phases_and_core_stats():
    line = summary_line({"export": 0.0123, "build": 0.002, "render": 1.5},
                        {"bvh_seconds": 0.25, "render_seconds": 1.0, "primary_rays": 10_000_000,
                         "shadow_rays": 2_000_000, "secondary_rays": 340_000})
    assert line == "Done | Export 12 ms | Build 2 ms | BVH 250 ms | Render 1.50 s | 12.3 Mrays/s"


def test_memory_check_names_the_resolution_and_the_shortfall(tmp_path):
    from morpho.engine.memory import available_bytes, memory_problem
    meminfo = tmp_path / "meminfo"
    meminfo.write_text("MemTotal: 100 kB\nMemAvailable:   2048 kB\n")
    assert available_bytes(str(meminfo)) == 2048 * 1024
    assert available_bytes(str(tmp_path / "missing")) is None
    assert memory_problem(64, 64, available=2**30) is None
    message = memory_problem(65536, 65536, available=24 * 2**30)
    assert "65536x65536" in message and "320.0 GiB" in message and "24.0 GiB" in message


@needs_scene
def test_motion_keys_the_core_rejects_leave_the_object_and_camera_still_with_a_warning():
    # A NaN-driven animation with motion blur on: the frame renders, without blur, and says so.
    data = simple_scene_data()
    nan_key = np.full((4, 4), np.nan)
    data.instances[0].name = "Driven"
    data.instances[0].motion = np.stack([np.eye(4), nan_key])
    data.camera["motion"] = np.stack([data.camera["matrix"], nan_key])
    warnings = []
    scene = build_scene(morpho_core, data, warn=warnings.append)
    assert any("Object 'Driven'" in w and "without motion blur" in w and "motion key 1" in w for w in warnings), warnings
    assert any("camera's motion blur is left out" in w for w in warnings), warnings
    assert np.isfinite(scene.render(data.settings)["combined"]).all()
    with pytest.raises(ValueError, match="motion key 1"):
        build_scene(morpho_core, data)  # without `warn`: the core's error, as before
