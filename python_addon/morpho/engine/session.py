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

# For tests of Ctrl-C at every phase (tests/blender/test_blender_robustness.py):
# MORPHO_DEBUG_PAUSE="build:5" holds the render for up to 5 s at the start of that phase
# ("export", "build", "bvh" or "render"), until Blender's break flag (Ctrl-C, Esc) is set.
_PAUSE_ENV = "MORPHO_DEBUG_PAUSE"


def settings_for_core(core, exported, use_pass_hybrid, warn):
    """The export's render settings adjusted to what this core and this frame need, checked by the
    core before the scene is built: ExportError or the core's ValueError (naming the key)."""
    settings, warning = render_settings.with_supported_representation(exported, core_accepts_auto(core))
    if warning:
        warn(warning)
    for problem in render_settings.settings_problems(settings):
        raise ExportError(problem)
    path = settings.get("spectral_exr")
    if path:
        try:
            os.makedirs(os.path.dirname(path) or ".", exist_ok=True)
        except OSError as error:
            # The frame and its passes still render; only the spectral file is lost.
            warn(f"the spectral EXR is not written: cannot create the folder of '{path}' ({error.strerror or error})")
            settings = {key: value for key, value in settings.items() if key != "spectral_exr"}
    # The hybrid passes cost memory traffic: the core makes them only when the layer shows them.
    settings = dict(settings, hybrid_passes=bool(use_pass_hybrid))
    core.check_render_settings(settings)
    return settings


class RenderCancelled(Exception):
    """The user cancelled the render between two phases."""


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
        self._render_held = False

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

    def _hold(self, phase):
        """The test pause of MORPHO_DEBUG_PAUSE at `phase`: until its time is up or Ctrl-C."""
        name, _, seconds = os.environ.get(_PAUSE_ENV, "").partition(":")
        if name != phase:
            return
        end = time.monotonic() + float(seconds or 5.0)
        while time.monotonic() < end and not self.cancelled():
            time.sleep(0.02)

    def _progress_with_pause(self, done, total):
        if done == 0 and not self._render_held:  # the tiles are about to start
            self._render_held = True
            self.status("Rendering 0%")
            self._hold("render")
        self.on_progress(done, total)

    def _report_core_warnings(self, scene):
        for text in scene.warnings():
            if text not in self._reported_core_warnings:
                self._reported_core_warnings.add(text)
                self.report.warning(text)

    def _phase(self, phase, status):
        """Starts a phase: its status line, the test pause, and a cancel check before it."""
        self.status(status)
        self._hold(phase)
        if phase != "export" and self.cancelled():  # the export checks as it walks the scene
            raise RenderCancelled(phase)

    def _timed(self, phase, function, *args, **kwargs):
        start = time.perf_counter()
        try:
            return function(*args, **kwargs)
        finally:
            self.timings[phase] = time.perf_counter() - start

    def _settings(self, core, data):
        return settings_for_core(core, data.settings, self.depsgraph.view_layer.morpho.use_pass_hybrid,
                                 self.report.warning)

    def _passes(self, output, registered):
        """{name: image} of every registered pass (the Render Region's size, as the core made them)."""
        passes, missing = result_writer.layer_passes(output, [name for name, _, _ in registered],
                                                     self.depsgraph.view_layer.morpho.use_pass_hybrid)
        if missing:  # a core that does not write them: say so rather than leave black passes
            self.report.warning(f"this morpho_core did not write the passes {', '.join(missing)}")
        return passes

    def export_frame(self, core):
        """(SceneData, render settings) of this view layer's frame, as the core takes them (no
        Render Region): the export's warnings reported. The farm dumps this for its tiles
        (export/frame_file.py, farm/morpho_farm/blender_export.py)."""
        self._phase("export", "Exporting scene")
        engine = self.engine
        camera = engine.camera_override or self.depsgraph.scene.camera
        data = self._timed("export", export_scene, self.depsgraph, camera, should_stop=self.cancelled,
                           blend_path=self.blend_path, layer=self.layer_suffix(), frame_set=engine.frame_set)
        for text in data.warnings:
            self.report.warning(text)
        if not data.instances:
            self.report.warning("the scene has no visible mesh objects: the image shows only the world")
        return data, self._settings(core, data)

    def _release_kept_buffers(self):
        """After the render (its images are in Blender's result now), the core's freed frame and
        pass buffers, which it keeps for the next render of the same size, go back to the system
        unless Persistent Data (Render Properties > Performance) asks to keep render data between
        renders, as Cycles does with it."""
        if getattr(self.depsgraph.scene.render, "use_persistent_data", False):
            return
        try:
            core = load_core()
        except CoreUnavailable:  # reported by the render itself
            return
        if hasattr(core, "release_kept_buffers"):  # an older core keeps them
            core.release_kept_buffers()

    def _render(self):
        core = load_core()
        engine = self.engine
        if engine.resolution_x < 1 or engine.resolution_y < 1:
            raise ExportError("the render has zero size: check Resolution and its percentage")
        problem = memory_problem(engine.resolution_x, engine.resolution_y)
        if problem:
            raise ExportError(problem)
        data, settings = self.export_frame(core)

        # A Render Region: the core traces only its pixels (its rows count from the top) and
        # returns images of the region's size, which is Blender's result's size.
        region = result_writer.render_region(self.depsgraph.scene.render, engine.resolution_x, engine.resolution_y)
        expected = (engine.resolution_y, engine.resolution_x)
        if region is not None:
            x0, y0, x1, y1 = region
            settings = dict(settings, region=[x0, engine.resolution_y - y1, x1, engine.resolution_y - y0])
            expected = (y1 - y0, x1 - x0)

        self._phase("build", "Building scene")
        scene = self._timed("build", build_scene, core, data, warn=self.report.warning)
        self._report_core_warnings(scene)

        self._phase("bvh", "Building BVH")
        output = self._timed("render", scene.render, settings,
                             progress=self._progress_with_pause, cancel=self.cancelled)
        self._report_core_warnings(scene)
        # What the render itself changed or dropped (clamped depth, clamped or dropped samples).
        for text in output.get("warnings", []):
            self.report.warning(text)

        image = output["combined"]
        if image.shape[:2] != expected:
            raise ExportError(f"the core rendered {image.shape[1]}x{image.shape[0]} pixels but Blender "
                              f"expects {expected[1]}x{expected[0]}")
        top_first = not settings["rows_bottom_up"]
        layer = self.depsgraph.view_layer
        registered = list(render_passes(layer, self.depsgraph.scene))
        passes = self._passes(output, registered)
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
        except (RenderCancelled, KeyboardInterrupt) as cancelled:
            where = {"build": "before building the scene", "bvh": "before building the BVH"}.get(str(cancelled), "")
            self.report.warning(f"render cancelled {where}".strip())
            self.status("Cancelled")
        except MemoryError as error:  # the core names the frame size and what it needs
            self.report.error(f"cannot render this scene: {error}")
        except CoreUnavailable as error:
            self.report.error(str(error))
        except ValueError as error:  # ExportError, and the core's InputError
            self.report.error(f"cannot render this scene: {error}")
        except Exception as error:  # a bug: fail visibly with the details on the console
            traceback.print_exc()
            self.report.error(f"internal error ({type(error).__name__}: {error}); "
                              "the details are printed on the console")
        finally:
            self._release_kept_buffers()
