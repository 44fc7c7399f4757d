"""Drawing a session picture in the 3D viewport: a scene-linear float texture drawn between
bind_display_space_shader() and unbind_display_space_shader(), so Blender's colour management
(view transform, look, exposure, dither) applies as it does to Cycles' viewport
(shared/TOOLCHAIN.md, "Viewport rendering"). Main thread only (Blender's GPU module)."""

import time

import gpu
from gpu_extras.presets import draw_texture_2d


class PictureTexture:
    """The latest picture as a GPU texture; replaced when a newer picture arrives."""

    def __init__(self):
        self.texture = None
        self.version = 0
        self.upload_seconds = 0.0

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
        gpu.state.blend_set("ALPHA_PREMULT")
        engine.bind_display_space_shader(scene)
        draw_texture_2d(self.texture, (0, 0), width, height)
        engine.unbind_display_space_shader()
        gpu.state.blend_set("NONE")

    def free(self):
        self.texture = None


def max_texture_size():
    return gpu.capabilities.max_texture_size_get()
