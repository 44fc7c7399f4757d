"""The Rendered viewport: one ViewportSession per 3D view in Rendered shading (BlendLuxCore's
engine/viewport.py, Cycles' viewport session).

    view_update -> ViewportSession.update: the scene cache (export/caches) turns the depsgraph's
                   updates into edits, the writer applies them to the core scene while the
                   core's RenderSession pauses between waves, and it restarts coarse.
    view_draw   -> ViewportSession.draw: the region's own view (any navigation, camera view,
                   orthographic) and the render border become the session's camera and
                   settings; the latest picture is drawn as a scene-linear texture.

The core session renders on its own thread and never calls Python: a timer polls for new
pictures and asks the rendered 3D views to redraw. Sessions stop when their engine is freed
(leaving Rendered, switching engine, closing the view), before a file loads and at exit.
"""

import atexit
import collections
import os
import time
import traceback
import weakref

import numpy as np

from ..core_loader import load_core
from ..export import settings as render_settings
from ..export import view_camera
from ..export.caches.edits import same
from ..export.caches.scene_cache import SceneCache
from ..export.depsgraph import camera_data
from ..export.scene_data import ExportError
from .memory import viewport_pixel_size
from .scene_writer import CoreSceneWriter

# How often the timer looks for new pictures (s): the latency it adds to a drawn edit.
POLL_INTERVAL_S = 0.01
# After an edit or a view change, a redraw waits this long at most for the coarse picture that
# shows it (a few milliseconds of rendering), so that this redraw shows the edit instead of the
# next one: with software OpenGL on a busy machine a redraw takes hundreds of milliseconds.
FIRST_PICTURE_WAIT_S = 0.05
# Events kept per session for benchmarks and tests (ViewportSession.trace).
TRACE_LENGTH = 4096
# The viewport's render threads run this much nicer than Blender (Linux nice): the UI thread,
# and on machines without a GPU the software rasteriser drawing the viewport, come first.
THREAD_NICE = 10
# After a view change alone (orbit, pan, zoom), the session refines the view's first picture only
# once no other view came for this long: while the view keeps moving only first pictures render,
# and the CPU goes to drawing them (without a GPU, to Blender's software rasteriser).
VIEW_SETTLE_S = 0.1

_live = weakref.WeakSet()


def live_sessions():
    """The viewport sessions that are rendering now."""
    return [session for session in _live if session.running]


def stop_all():
    for session in list(_live):
        session.stop()


class ViewState:
    """What view_draw derives from the region: the camera, the border, the pixel size."""

    def __init__(self, camera, region, pixel_size, warning):
        self.camera = camera            # camera dict at the region's full resolution
        self.region = region            # render border in core pixels (rows from the top) or None
        self.pixel_size = pixel_size
        self.warning = warning

    @classmethod
    def from_context(cls, context, depsgraph, requested_pixel_size, max_texture_size):
        region, rv3d, space = context.region, context.region_data, context.space_data
        width, height = int(region.width), int(region.height)
        camera = view_camera.camera_from_view(np.array(rv3d.view_matrix), np.array(rv3d.window_matrix), width, height)
        scene = depsgraph.scene
        border = None
        if rv3d.view_perspective == "CAMERA":
            cam = scene.camera.evaluated_get(depsgraph) if scene.camera is not None else None
            if cam is not None and cam.type == "CAMERA":
                # The camera's depth of field, as the final render exports it (its warnings are
                # the final render's to give).
                camera = view_camera.with_camera_lens(camera, camera_data(depsgraph, scene.camera, scene.render)[0])
            if scene.render.use_border and cam is not None and cam.type == "CAMERA":
                corners = [cam.matrix_world @ corner for corner in cam.data.view_frame(scene=scene)]
                frame = view_camera.camera_frame_fractions(np.array(rv3d.perspective_matrix), corners, width, height)
                render = scene.render
                border = view_camera.camera_view_border(
                    frame, (render.border_min_x, render.border_min_y, render.border_max_x, render.border_max_y))
        elif space.use_render_border:
            border = (space.render_border_min_x, space.render_border_min_y,
                      space.render_border_max_x, space.render_border_max_y)
        pixels = view_camera.region_from_fractions(border, width, height) if border is not None else None
        pixel_size, warning = viewport_pixel_size(width, height, requested_pixel_size, max_texture_size)
        return cls(camera, pixels, pixel_size, warning)


class ViewportSession:
    def __init__(self, blend_path=""):
        self.core = load_core()
        self.cache = SceneCache(os.path.dirname(blend_path) if blend_path else None)
        self.warnings = []       # user-facing messages, newest last
        self.writer = CoreSceneWriter(self.core, warn=self._warn)
        self.session = None      # the core RenderSession, started at the first draw
        self.texture = None      # viewport_draw.PictureTexture, made at the first draw
        self.scene_version = 0
        self.error = None
        self.running = True
        self._view = None
        self._settings = None
        self.trace = collections.deque(maxlen=TRACE_LENGTH)
        self.draw_seconds = collections.deque(maxlen=TRACE_LENGTH)  # each view_draw's own time
        self._last_picture = None
        _live.add(self)

    def _warn(self, text):
        if text not in self.warnings:
            self.warnings.append(text)
            print(f"Warning: Morpho: {text}", flush=True)

    def _record(self, event, **values):
        # time.monotonic(): the clock of the core's picture timestamps (published_at).
        self.trace.append(dict(values, event=event, t=time.monotonic()))

    # view_update
    def update(self, depsgraph):
        start = time.monotonic()
        first = self.cache.syncs == 0
        edits = self.cache.sync(depsgraph, None if first else depsgraph.updates)
        for text in edits.warnings:
            self._warn(text)
        if not edits:
            return
        exported = paused = time.monotonic()
        if self.session is None:
            self.writer.apply(edits)
        else:
            self.session.begin_edit()  # waits for the wave in flight to stop
            paused = time.monotonic()
            try:
                self.writer.apply(edits)
            finally:
                self.scene_version = self.session.end_edit(self.core.SESSION_SCENE_CHANGED)
        end = time.monotonic()
        # export: Blender data -> plain data; pause: the wave in flight stopping; apply: the core
        # scene's edits (a first sync builds the whole core scene).
        self._record("sync", scene_version=self.scene_version, edits=edits.summary(), seconds=end - start,
                     first=first, export_seconds=exported - start, pause_seconds=paused - exported,
                     apply_seconds=end - paused)

    # view_draw
    def _viewport_settings(self, scene, view):
        morpho = scene.morpho
        settings = render_settings.viewport_render_settings(morpho, scene.render, view.region,
                                                            frame=scene.frame_current, world=scene.world)
        return (settings, view.pixel_size, int(morpho.preview_start_resolution))

    def _apply_view(self, context, depsgraph):
        from .viewport_draw import max_texture_size

        import bpy

        scene = depsgraph.scene
        requested = render_settings.viewport_pixel_size(scene.morpho.preview_pixel_size,
                                                        bpy.context.preferences.system.pixel_size)
        view = ViewState.from_context(context, depsgraph, requested, max_texture_size())
        if view.warning:
            self._warn(view.warning)
        settings = self._viewport_settings(scene, view)
        if self.session is None:
            self.writer.scene.set_camera(view.camera)
            self.session = self.core.RenderSession(self.writer.scene, *settings, thread_nice=THREAD_NICE,
                                                   view_settle_seconds=VIEW_SETTLE_S)
            self.session.start()
            self._record("start", scene_version=0)
        else:
            if self._view is None or not same(view.camera, self._view.camera):
                # Never waits for the render threads: this runs at every redraw of an orbit.
                self.scene_version = self.session.set_camera(view.camera)
                self._record("view", scene_version=self.scene_version)
            if not same(settings, self._settings):
                self.scene_version = self.session.set_settings(*settings)
                self._record("settings", scene_version=self.scene_version)
        self._view, self._settings = view, settings

    def draw(self, engine, context, depsgraph):
        start = time.monotonic()
        region = context.region
        if region.width < 1 or region.height < 1:
            return
        try:
            self._apply_view(context, depsgraph)
            self.error = None
        except (ExportError, ValueError) as error:  # this view cannot render; the last picture stays
            if str(error) != self.error:
                print(f"Error: Morpho: {error}", flush=True)
            self.error = str(error)
        if self.session is not None:
            self._draw_picture(engine, depsgraph.scene, region)
        engine.update_stats("", self.status_text())
        self.draw_seconds.append(time.monotonic() - start)

    def _draw_picture(self, engine, scene, region):
        from .viewport_draw import PictureTexture

        if self.texture is None:
            self.texture = PictureTexture()
        picture = None
        behind = self._last_picture is None or self._last_picture["scene_version"] < self.scene_version
        if behind and self.session.status()["state"] == "rendering":
            picture = self.session.wait_picture(self.scene_version, FIRST_PICTURE_WAIT_S)
            if picture is not None and picture["version"] <= self.texture.version:
                picture = None
        if picture is None:
            picture = self.session.picture(self.texture.version)
        if picture is not None:
            self.texture.upload(picture)
            self._last_picture = {key: value for key, value in picture.items() if key != "pixels"}
            self._record("draw", version=picture["version"], scene_version=picture["scene_version"],
                         divider=picture["divider"], samples=picture["samples"], complete=picture["complete"],
                         upload_seconds=self.texture.upload_seconds, width=picture["width"],
                         height=picture["height"], published_at=picture["published_at"],
                         seconds=picture["seconds"], timings=picture["timings"])
        self.texture.draw(engine, scene, region.width, region.height)

    def has_new_picture(self):
        if self.session is None or self.texture is None:
            return False
        return self.session.picture(self.texture.version) is not None

    def status(self):
        return self.session.status() if self.session is not None else {"state": "idle", "error": ""}

    def status_text(self):
        if self.error:
            return f"Morpho: {self.error}"
        status = self.status()
        if status["state"] == "failed":
            return f"Morpho: {status['error']}"
        picture = self._last_picture
        if picture is None:
            return "Morpho: starting"
        if picture["divider"] > (self._view.pixel_size if self._view else 1):
            text = f"Rendering (1/{picture['divider']} resolution)"
        else:
            text = f"Sample {picture['samples']}/{picture['target_samples']}"
            if picture["complete"]:
                text += f" | Done in {picture['seconds']:.2f} s"
        if self.warnings:
            text += f" | Warning: {self.warnings[-1]}"
        return text

    def stop(self):
        """Stops the render thread (joins it); the session can then be dropped."""
        if not self.running:
            return
        self.running = False
        if self.session is not None:
            self.session.stop()
        if self.texture is not None:
            self.texture.free()
        _live.discard(self)


def _rendered_view3d_areas():
    import bpy

    for window in bpy.context.window_manager.windows:
        for area in window.screen.areas:
            if area.type == "VIEW_3D" and area.spaces.active.shading.type == "RENDERED":
                yield window, area


def _poll():
    """Redraws the rendered 3D views when a session has a new picture; stops sessions whose
    engine Blender dropped without freeing it (no rendered view is left)."""
    try:
        sessions = live_sessions()
        if not sessions:
            return None  # unregisters the timer until the next session starts
        areas = list(_rendered_view3d_areas())
        if not areas:
            stop_all()
            return None
        if any(session.has_new_picture() for session in sessions):
            # The view's own region only: its header, toolbar and sidebar show nothing new. (No
            # reference to the RenderEngine is kept for its tag_redraw(): it would outlive the
            # engine Blender frees.)
            for _, area in areas:
                for region in area.regions:
                    if region.type == "WINDOW":
                        region.tag_redraw()
    except Exception:  # a timer must never raise into Blender's event loop
        traceback.print_exc()
    return POLL_INTERVAL_S


def ensure_polling():
    import bpy

    if not bpy.app.timers.is_registered(_poll):
        bpy.app.timers.register(_poll, first_interval=POLL_INTERVAL_S, persistent=True)


def _load_pre(*_args):
    stop_all()


def register():
    import bpy

    if _load_pre not in bpy.app.handlers.load_pre:
        bpy.app.handlers.load_pre.append(bpy.app.handlers.persistent(_load_pre))
    atexit.register(stop_all)


def unregister():
    import bpy

    stop_all()
    if _load_pre in bpy.app.handlers.load_pre:
        bpy.app.handlers.load_pre.remove(_load_pre)
    if bpy.app.timers.is_registered(_poll):
        bpy.app.timers.unregister(_poll)
    atexit.unregister(stop_all)
