"""Drawing a session picture in the 3D viewport: a scene-linear float texture drawn between
bind_display_space_shader() and unbind_display_space_shader(), so Blender's colour management
(view transform, look, exposure, dither) applies as it does to Cycles' viewport
(shared/TOOLCHAIN.md, "Viewport rendering"). Main thread only (Blender's GPU module)."""

import time

import gpu
from gpu_extras.batch import batch_for_shader


class PictureTexture:
    """The latest picture as a GPU texture; replaced when a newer picture arrives. The unit quad
    and its shader are made once (gpu_extras' draw_texture_2d builds a new vertex buffer at every
    call) and scaled to the region when drawn."""

    def __init__(self):
        self.texture = None
        self.version = 0
        self.upload_seconds = 0.0
        self._shader = None
        self._batch = None

    def upload(self, picture):
        """A session picture (RenderSession.picture()) -> the texture to draw."""
        start = time.monotonic()
        pixels = picture["pixels"]  # (H, W, 4) float32, rows bottom-up, within the half range
        buffer = gpu.types.Buffer("FLOAT", pixels.size, pixels)
        self.texture = gpu.types.GPUTexture((picture["width"], picture["height"]), format="RGBA16F", data=buffer)
        self.version = picture["version"]
        self.upload_seconds = time.monotonic() - start

    def draw(self, engine, scene, width, height):
        """Covers the whole region: the picture's view is the region's (at its divider)."""
        if self.texture is None:
            return
        if self._batch is None:
            self._shader = gpu.shader.from_builtin("IMAGE")
            corners = ((0, 0), (1, 0), (1, 1), (0, 1))
            self._batch = batch_for_shader(self._shader, "TRI_FAN", {"pos": corners, "texCoord": corners})
        gpu.state.blend_set("ALPHA_PREMULT")
        engine.bind_display_space_shader(scene)
        with gpu.matrix.push_pop():
            gpu.matrix.scale((width, height))
            self._shader.uniform_sampler("image", self.texture)
            self._batch.draw(self._shader)
        engine.unbind_display_space_shader()
        gpu.state.blend_set("NONE")

    def free(self):
        self.texture = None
        self._batch = self._shader = None


def max_texture_size():
    return gpu.capabilities.max_texture_size_get()
