"""Inside Blender: node parity cases of the textures (Noise, Voronoi, Checker, Gradient, Image,
Environment) and the small test images they read (files written here, packed, missing)."""

import os

import bpy
import numpy as np


def noise_case(dimensions, detail=2.0, distortion=0.0, roughness=0.5, output="Fac", scale=3.0, default_vector=False):
    def build(t):
        x, _, _ = t.xyz()
        inputs = {"Scale": scale, "Detail": detail, "Roughness": roughness, "Distortion": distortion,
                  "W": t.ramp(x, 2.0, 0.3)}
        if not default_vector:
            inputs["Vector"] = t.generated()
        node = t.node("ShaderNodeTexNoise", inputs, noise_dimensions=dimensions)
        return node.outputs[output]
    return build


def voronoi_case(feature, dimensions="3D", metric="EUCLIDEAN", output=None):
    def build(t):
        x, _, _ = t.xyz()
        node = t.node("ShaderNodeTexVoronoi", {"Vector": t.generated(), "Scale": 4.0, "W": t.ramp(x, 1.5, 0.2),
                                              "Randomness": 0.9, "Smoothness": 0.6, "Exponent": 1.5},
                      feature=feature, voronoi_dimensions=dimensions, distance=metric)
        return node.outputs[output or ("Radius" if feature == "N_SPHERE_RADIUS" else "Distance")]
    return build


def checker_case(t):
    return t.node("ShaderNodeTexChecker", {"Vector": t.generated(), "Scale": 3.3, "Color1": (0.9, 0.2, 0.1, 1.0),
                                          "Color2": (0.1, 0.3, 0.8, 1.0)}).outputs["Color"]


def gradient_case(gradient_type):
    def build(t):
        vector = t.signed_vector() if gradient_type in ("RADIAL", "SPHERICAL", "QUADRATIC_SPHERE") else t.generated()
        node = t.node("ShaderNodeTexGradient", gradient_type=gradient_type)
        scaled = t.node("ShaderNodeVectorMath", {0: vector, 3: 0.5}, operation="SCALE").outputs[0]
        t.links.new(scaled if gradient_type in ("RADIAL", "SPHERICAL", "QUADRATIC_SPHERE") else vector,
                    node.inputs["Vector"])
        return node.outputs["Fac"]
    return build


def image_case(image, interpolation="Linear", extension="REPEAT", output="Color", tiled=False):
    def build(t):
        vector = t.uv()
        if tiled:
            vector = t.node("ShaderNodeMapping", {"Vector": vector, "Scale": (2.2, 1.7, 1.0),
                                                 "Location": (-0.6, -0.35, 0.0)}).outputs[0]
        node = t.image(image, vector, interpolation=interpolation, extension=extension)
        return node.outputs[output]
    return build


def environment_case(t):
    x, y, _ = t.xyz()
    # Away from the poles, where the equirectangular map shrinks the image (Morpho filters there,
    # Cycles point-samples).
    direction = t.vec(t.ramp(x, 2.0, 0.3), t.ramp(y, 1.6, -0.8), 0.35)
    node = t.node("ShaderNodeTexEnvironment", {"Vector": direction})
    node.image = t.images["sky"]
    return node.outputs["Color"]


def make_images(out_dir):
    """Small test images: an 8-bit sRGB PNG with alpha (file), a float EXR (Non-Color, file), a
    packed image, a grey one, a missing file and a 16 x 8 HDR sky."""
    images = {}
    rng = np.random.default_rng(7)
    def saved(name, width, height, pixels, filename, fmt, colorspace, float_buffer=False):
        image = bpy.data.images.new(name, width, height, alpha=True, float_buffer=float_buffer)
        image.pixels.foreach_set(pixels.astype(np.float32).ravel())
        image.filepath_raw = os.path.join(out_dir, filename)
        image.file_format = fmt
        image.save()
        image.colorspace_settings.name = colorspace
        return image
    rgba = rng.uniform(0.0, 1.0, (6, 6, 4))
    rgba[..., 3] = rng.uniform(0.2, 1.0, (6, 6))
    images["png"] = saved("ParityPng", 6, 6, rgba, "parity.png", "PNG", "sRGB")
    hdr = rng.uniform(0.0, 3.0, (6, 6, 4))
    hdr[..., 3] = 1.0
    images["exr"] = saved("ParityExr", 6, 6, hdr, "parity.exr", "OPEN_EXR", "Non-Color", float_buffer=True)
    sky = np.ones((8, 16, 4))
    sky[..., :3] = rng.uniform(0.1, 4.0, (8, 16, 3))
    images["sky"] = saved("ParitySky", 16, 8, sky, "sky.exr", "OPEN_EXR", "Linear", float_buffer=True)
    packed = bpy.data.images.new("ParityPacked", 5, 4, alpha=True)
    packed_pixels = rng.uniform(0.0, 1.0, (4, 5, 4))
    packed_pixels[..., 3] = 1.0
    packed.pixels.foreach_set(packed_pixels.astype(np.float32).ravel())
    packed.pack()
    images["packed"] = packed
    grey = rng.uniform(0.0, 1.0, (6, 6, 4))
    grey[..., :3] = grey[..., :1]
    grey[..., 3] = 1.0
    images["grey"] = saved("ParityGrey", 6, 6, grey, "grey.png", "PNG", "Non-Color")
    grey_image = images["grey"]
    grey_image.file_format = "PNG"
    ys, xs = np.mgrid[0:6, 0:6] / 5.0
    smooth = np.stack([0.1 + 0.8 * xs, 0.2 + 0.6 * ys, 0.9 - 0.5 * xs, np.ones_like(xs)], axis=-1)
    images["smooth"] = saved("ParitySmooth", 6, 6, smooth, "smooth.exr", "OPEN_EXR", "Linear", float_buffer=True)
    missing = bpy.data.images.new("ParityMissing", 4, 4)
    missing.source = "FILE"
    missing.filepath_raw = os.path.join(out_dir, "does_not_exist.png")
    images["missing"] = missing
    return images
