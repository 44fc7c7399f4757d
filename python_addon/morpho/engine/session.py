"""One final render: export the depsgraph, build the core scene, render it, write the result.

Every failure ends as an ERROR report with a message the user can act on, never as an exception
escaping into Blender (which would write a blank image and exit 0 in `blender -b`).
"""

import os
import time
import traceback

from ..core_loader import CoreUnavailable, load_core
from ..export import settings as render_settings
from ..export.depsgraph import ExportCancelled, export_scene
from ..export.passes import cryptomatte_metadata, render_passes
from ..export.scene_data import ExportError
from . import result as result_writer
from .builder import build_scene
from .memory import memory_problem
from .report import Reporter

# Minimum time between two progress updates: in `blender -b` each one prints a line.
_PROGRESS_INTERVAL_S = 0.5


def format_seconds(seconds):
    return f"{seconds * 1000:.0f} ms" if seconds < 1.0 else f"{seconds:.2f} s"


def summary_line(timings, stats):
    """The final status line: the phases measured here plus the core's own counters."""
    parts = [f"Export {format_seconds(timings['export'])}", f"Build {format_seconds(timings['build'])}"]
    if "bvh_seconds" in stats:
        parts.append(f"BVH {format_seconds(stats['bvh_seconds'])}")
    parts.append(f"Render {format_seconds(timings['render'])}")
    rays = sum(stats.get(key, 0) for key in ("primary_rays", "shadow_rays", "secondary_rays"))
    if rays and stats.get("render_seconds", 0.0) > 0.0:
        parts.append(f"{rays / stats['render_seconds'] / 1e6:.1f} Mrays/s")
    if "mode" in stats:
        parts.append(f"Mode {stats['mode']}")
    if "spectral" in stats:
        share = stats.get("spectral_share", 0.0)
        parts.append(f"Spectral {100.0 * share:.1f}% ({stats['spectral']})")
    return "Done | " + " | ".join(parts)


_auto_accepted = {}


def core_accepts_auto(core):
    """Whether the core takes {"representation": "auto"}: a 1x1 render of an empty scene with
    it (milliseconds), asked once per loaded core."""
    if id(core) not in _auto_accepted:
        scene = core.Scene()
        scene.set_camera({"type": "ORTHO", "matrix": [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]],
                          "resolution_x": 1, "resolution_y": 1})
        try:
            scene.render({"samples": 1, "threads": 1, "spectral": {"representation": "auto"}})
            _auto_accepted[id(core)] = True
        except ValueError:
            _auto_accepted[id(core)] = False
    return _auto_accepted[id(core)]


class RenderSession:
    """preview: a material, world or light preview (Blender's preview scene, rendered in its
    preview job): the same render, without warnings about the preview scene itself."""

    def __init__(self, engine, depsgraph, echo=False, blend_path="", preview=False):
        self.engine = engine
        self.depsgraph = depsgraph
        self.blend_path = blend_path   # bpy.data.filepath, for '//' paths
        self.report = Reporter(engine, echo, warnings=not preview)
        self.timings = {}
        self._last_progress = (-1, 0.0)
        self._reported_core_warnings = set()

    def layer_suffix(self):
        """The view layer's name where a scene renders several (spectral EXR files per layer)."""
        scene = self.depsgraph.scene
        return render_settings.spectral_exr_layer(scene.render, scene.view_layers, self.depsgraph.view_layer.name)

    def status(self, text):
        self.engine.update_stats("", text)

    def on_progress(self, done, total):
        percent = int(100 * done / total) if total else 100
        last_percent, last_time = self._last_progress
        now = time.perf_counter()
        if percent != last_percent and (now - last_time >= _PROGRESS_INTERVAL_S or percent == 100):
            self._last_progress = (percent, now)
            self.status(f"Rendering {percent}%")
            self.engine.update_progress(done / total if total else 1.0)

    def cancelled(self):
        return bool(self.engine.test_break())

    def _report_core_warnings(self, scene):
        for text in scene.warnings():
            if text not in self._reported_core_warnings:
                self._reported_core_warnings.add(text)
                self.report.warning(text)

    def _timed(self, phase, function, *args, **kwargs):
        start = time.perf_counter()
        try:
            return function(*args, **kwargs)
        finally:
            self.timings[phase] = time.perf_counter() - start

    def _settings(self, core, data):
        """The export's render settings, adjusted to what this core and this frame need."""
        settings, warning = render_settings.with_supported_representation(data.settings, core_accepts_auto(core))
        if warning:
            self.report.warning(warning)
        for problem in render_settings.settings_problems(settings):
            raise ExportError(problem)
        path = settings.get("spectral_exr")
        if path:
            try:
                os.makedirs(os.path.dirname(path) or ".", exist_ok=True)
            except OSError as error:
                # The frame and its passes still render; only the spectral file is lost.
                self.report.warning(f"the spectral EXR is not written: cannot create the folder of "
                                    f"'{path}' ({error.strerror or error})")
                settings = {key: value for key, value in settings.items() if key != "spectral_exr"}
        # The hybrid passes cost memory traffic: the core makes them only when the layer shows them.
        return dict(settings, hybrid_passes=bool(self.depsgraph.view_layer.morpho.use_pass_hybrid))

    def _passes(self, output, registered, region, top_first):
        """{name: image} of every registered pass, cropped to the Render Region."""
        passes = {"Combined": output["combined"]}
        if self.depsgraph.view_layer.morpho.use_pass_hybrid:
            passes.update(result_writer.hybrid_passes(output))
        passes.update(output.get("passes", {}))
        missing = [name for name, _, _ in registered if name not in passes]
        if missing:  # a core that does not write them: say so rather than leave black passes
            self.report.warning(f"this morpho_core did not write the passes {', '.join(missing)}")
        return {name: result_writer.crop_to_region(passes[name], region, top_first)
                for name, _, _ in registered if name in passes}

    def _render(self):
        core = load_core()
        engine = self.engine
        if engine.resolution_x < 1 or engine.resolution_y < 1:
            raise ExportError("the render has zero size: check Resolution and its percentage")
        problem = memory_problem(engine.resolution_x, engine.resolution_y)
        if problem:
            raise ExportError(problem)
        self.status("Exporting scene")
        camera = engine.camera_override or self.depsgraph.scene.camera
        data = self._timed("export", export_scene, self.depsgraph, camera, should_stop=self.cancelled,
                           blend_path=self.blend_path, layer=self.layer_suffix(), frame_set=engine.frame_set)
        for text in data.warnings:
            self.report.warning(text)
        if not data.instances:
            self.report.warning("the scene has no visible mesh objects: the image shows only the world")

        settings = self._settings(core, data)
        # A Render Region: the core traces only its pixels (its rows count from the top).
        region = result_writer.render_region(self.depsgraph.scene.render, engine.resolution_x, engine.resolution_y)
        if region is not None:
            x0, y0, x1, y1 = region
            settings = dict(settings, region=[x0, engine.resolution_y - y1, x1, engine.resolution_y - y0])

        self.status("Building scene")
        scene = self._timed("build", build_scene, core, data, warn=self.report.warning)
        self._report_core_warnings(scene)

        self.status("Building BVH")
        output = self._timed("render", scene.render, settings,
                             progress=self.on_progress, cancel=self.cancelled)
        self._report_core_warnings(scene)
        for text in output.get("warnings", []):
            self.report.warning(text)

        image = output["combined"]
        expected = (engine.resolution_y, engine.resolution_x)
        if image.shape[:2] != expected:
            raise ExportError(f"the core rendered {image.shape[1]}x{image.shape[0]} pixels but Blender "
                              f"expects {expected[1]}x{expected[0]}")
        # Blender's result is the Render Region's size: keep that part of the frame.
        top_first = not settings["rows_bottom_up"]
        layer = self.depsgraph.view_layer
        registered = list(render_passes(layer, self.depsgraph.scene))
        passes = self._passes(output, registered, region, top_first)
        result_writer.add_passes(engine, layer.name, registered)
        bad = result_writer.write_passes(engine, passes, layer.name, top_first)
        result_writer.add_metadata(engine, cryptomatte_metadata(layer.name, output.get("cryptomatte", {}),
                                                                core.cryptomatte_metadata_prefix))
        if bad:
            self.report.warning(f"{bad} non-finite pixel values were written as 0 (a core bug: "
                                "please report it with the scene)")
        if output.get("cancelled"):
            self.report.warning("render cancelled; the image is incomplete")
            self.status("Cancelled")
            return
        self.status(summary_line(self.timings, output.get("stats", {})))

    def run(self):
        try:
            self._render()
        except ExportCancelled:
            self.report.warning("render cancelled while exporting the scene")
            self.status("Cancelled")
        except CoreUnavailable as error:
            self.report.error(str(error))
        except ValueError as error:  # ExportError, and the core's InputError
            self.report.error(f"cannot render this scene: {error}")
        except Exception as error:  # a bug: fail visibly with the details on the console
            traceback.print_exc()
            self.report.error(f"internal error ({type(error).__name__}: {error}); "
                              "the details are printed on the console")
