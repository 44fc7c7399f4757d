"""Run-time perturbations of the render core for `make test-mutations` (tests/mutations/run.py).

`apply(morpho_core)` patches the loaded module in place according to $MORPHO_MUTATION (nothing
happens without it): render results are perturbed after Scene.render returns, scene inputs
before Scene.add_light / add_material take them, module functions replaced. The pytest plugin
(tests/mutations/pytest_plugin.py) applies it to the module the tests import; inside Blender the
mutation run's copy of the add-on applies it in core_loader.load_core (this file is copied there
as morpho/_mutation_hooks.py). Self-contained: it runs in Blender's Python too.
"""
import os
import struct

import numpy as np

ENVIRONMENT = "MORPHO_MUTATION"


# -------------------------------------------------------------------------------------------
# A minimal OpenEXR writer (uncompressed scanlines, float32 channels, string attributes), so a
# perturbed spectral EXR can replace the core's without OpenImageIO's Python module.

def _attribute(name, kind, payload):
    return name.encode() + b"\0" + kind.encode() + b"\0" + struct.pack("<i", len(payload)) + payload


def write_exr(path, channels, attributes=None):
    """channels: {name: (H, W) array}, row 0 at the top; attributes: {name: str}."""
    names = sorted(channels)                     # EXR stores channels sorted by name
    height, width = np.asarray(channels[names[0]]).shape
    chlist = b"".join(n.encode() + b"\0" + struct.pack("<iB3xii", 2, 0, 1, 1) for n in names) + b"\0"
    box = struct.pack("<iiii", 0, 0, width - 1, height - 1)
    header = (_attribute("channels", "chlist", chlist) + _attribute("compression", "compression", b"\0")
              + _attribute("dataWindow", "box2i", box) + _attribute("displayWindow", "box2i", box)
              + _attribute("lineOrder", "lineOrder", b"\0") + _attribute("pixelAspectRatio", "float", struct.pack("<f", 1.0))
              + _attribute("screenWindowCenter", "v2f", struct.pack("<ff", 0.0, 0.0))
              + _attribute("screenWindowWidth", "float", struct.pack("<f", 1.0)))
    for key, value in (attributes or {}).items():
        header += _attribute(key, "string", value.encode())
    header += b"\0"
    start = 8 + len(header) + 8 * height
    row_bytes = 8 + 4 * width * len(names)
    offsets = struct.pack(f"<{height}Q", *(start + y * row_bytes for y in range(height)))
    data = np.stack([np.asarray(channels[n], np.float32) for n in names], axis=1)   # (H, C, W)
    with open(path, "wb") as stream:
        stream.write(struct.pack("<ii", 20000630, 2) + header + offsets)
        for y in range(height):
            stream.write(struct.pack("<ii", y, 4 * width * len(names)) + data[y].astype("<f4").tobytes())


def spectral_channel_name(wavelength_nm):
    return "S0." + ("%f" % wavelength_nm).replace(".", ",") + "nm"


def rewrite_spectral_exr(result, settings, band_values):
    """Writes the render's spectral EXR again with band i holding band_values[..., i] (top row
    first, as the core writes it) and the render's RGBA."""
    path = settings.get("spectral_exr")
    if not path or result.get("spectrum") is None:
        return
    rgba, bands = np.asarray(result["combined"]), np.asarray(band_values)
    if settings.get("rows_bottom_up"):
        rgba, bands = rgba[::-1], bands[::-1]
    channels = {c: rgba[..., i] for i, c in enumerate("RGBA")}
    for i, wavelength in enumerate(result["wavelengths_nm"]):
        channels[spectral_channel_name(float(wavelength))] = bands[..., i]
    write_exr(path, channels, {"spectralLayoutVersion": "1.0", "emissiveUnits": "W.m^-2.sr^-1"})


# -------------------------------------------------------------------------------------------
# The perturbations. Each takes (result, settings) after a render and changes the result (or a
# file) in place; input perturbations take a description dict and return the one to use.

def spectrum_scaled(result, settings):
    if result.get("spectrum") is not None:
        result["spectrum"] *= np.float32(1.05)


def spectrum_reversed(result, settings):
    if result.get("spectrum") is not None:
        result["spectrum"] = np.ascontiguousarray(result["spectrum"][..., ::-1])


def exr_bands_scaled(result, settings):
    if result.get("spectrum") is not None:
        rewrite_spectral_exr(result, settings, result["spectrum"] * np.float32(1.05))


def exr_bands_reversed(result, settings):
    if result.get("spectrum") is not None:
        rewrite_spectral_exr(result, settings, result["spectrum"][..., ::-1])


def hybrid_shell_brighter(result, settings):
    """Hybrid renders: every pixel that did spectral work (mask > 0.5) 3 % brighter."""
    mask = result.get("spectral_mask")
    if settings.get("mode", "hybrid") == "hybrid" and mask is not None:
        result["combined"][mask > 0.5, :3] *= np.float32(1.03)


def sun_angle_zero(desc):
    return dict(desc, angle=0.0) if desc.get("type") == "SUN" else desc


def sphere_radius_zero(desc):
    return dict(desc, radius=0.0) if desc.get("type") in ("POINT", "SPOT") else desc


def ellipse_as_rectangle(desc):
    return dict(desc, shape="RECTANGLE") if desc.get("type") == "AREA" and desc.get("shape") == "ELLIPSE" else desc


def gold_as_copper(desc):
    """The conductor and film elements' "Au" read as copper (wrong optical constants)."""
    def swap(n):
        return "Cu" if n == "Au" else n
    elements = []
    for element in desc.get("elements", []):
        element = dict(element)
        if element.get("type") == "conductor":
            element["n"] = swap(element.get("n"))
        if element.get("type") == "thin_film" and "layers" in element:
            element["substrate"] = swap(element.get("substrate"))
            element["layers"] = [dict(layer, n=swap(layer.get("n"))) for layer in element["layers"]]
        elements.append(element)
    return dict(desc, elements=elements)


def glass_ior_ignored(desc):
    """Every glass at the default index 1.45 whatever its "ior"."""
    return dict(desc, elements=[dict(e, ior=1.45) if e.get("type") == "glass" else e for e in desc.get("elements", [])])


def dispersion_reversed(desc):
    """A tabulated n(l) of a spectral dielectric read in reverse wavelength order."""
    elements = []
    for element in desc.get("elements", []):
        n = element.get("n")
        if element.get("type") == "spectral_dielectric" and isinstance(n, dict):
            element = dict(element, n=dict(n, n=list(n["n"])[::-1], k=list(n["k"])[::-1]))
        elements.append(element)
    return dict(desc, elements=elements)


def rough_lobes_sharper(desc):
    """Roughness of films and conductors read as half its value."""
    def halve(e):
        return dict(e, roughness=0.5 * e["roughness"]) if e.get("type") in ("thin_film", "conductor") and e.get("roughness") else e
    return dict(desc, elements=[halve(e) for e in desc.get("elements", [])])


# Improvements (tests must not fail on them; xfail tests may pass).
def rgb_mode_exact(core):
    """The three-wavelength shortcut made exact: mode "rgb" renders as hybrid with 400 bins."""
    render = core.Scene.render

    def exact(self, settings, *args, **kwargs):
        if settings.get("mode") != "rgb":
            return render(self, settings, *args, **kwargs)
        spectral = dict(settings.get("spectral", {}), samples=400, representation="sampled")
        result = render(self, dict(settings, mode="hybrid", spectral=spectral), *args, **kwargs)
        # What an RGB-mode render returns: Combined, and no spectral passes (no spectral work).
        for name in ("rgb_part", "spectral_part", "spectral_mask", "spectrum", "wavelengths_nm"):
            result[name] = None
        result["stats"] = dict(result["stats"], mode="rgb")
        return result
    core.Scene.render = exact


def sun_upsampling_exact(core):
    """Sun's RGB -> spectrum replaced by Jakob-Hanika's (which reproduces every colour)."""
    upsample = core.spectrum_from_linear_srgb

    def exact(rgb, wavelengths_nm, method="jakob_hanika", kind="reflectance", *args, **kwargs):
        return upsample(rgb, wavelengths_nm, "jakob_hanika" if method == "sun" else method, kind, *args, **kwargs)
    core.spectrum_from_linear_srgb = exact


AFTER_RENDER = {f.__name__: f for f in (spectrum_scaled, spectrum_reversed, exr_bands_scaled, exr_bands_reversed,
                                       hybrid_shell_brighter)}
LIGHT_INPUT = {f.__name__: f for f in (sun_angle_zero, sphere_radius_zero, ellipse_as_rectangle)}
MATERIAL_INPUT = {f.__name__: f for f in (gold_as_copper, glass_ior_ignored, dispersion_reversed, rough_lobes_sharper)}
MODULE = {f.__name__: f for f in (rgb_mode_exact, sun_upsampling_exact)}
NAMES = sorted({**AFTER_RENDER, **LIGHT_INPUT, **MATERIAL_INPUT, **MODULE})


def apply(core, name=None):
    """Patches morpho_core `core` with the perturbation `name` (default: $MORPHO_MUTATION)."""
    name = name or os.environ.get(ENVIRONMENT, "")
    if not name or getattr(core, "_mutation_applied", None) == name:
        return
    if name not in NAMES:
        raise ValueError(f"unknown run-time mutation {name!r}; known: {', '.join(NAMES)}")
    core._mutation_applied = name
    scene = core.Scene
    if name in AFTER_RENDER:
        render, perturb = scene.render, AFTER_RENDER[name]

        def perturbed_render(self, settings, *args, **kwargs):
            result = render(self, settings, *args, **kwargs)
            perturb(result, settings)
            return result
        scene.render = perturbed_render
    elif name in LIGHT_INPUT:
        add_light, perturb = scene.add_light, LIGHT_INPUT[name]
        scene.add_light = lambda self, desc: add_light(self, perturb(dict(desc)))
    elif name in MATERIAL_INPUT:
        add_material, perturb = scene.add_material, MATERIAL_INPUT[name]
        scene.add_material = lambda self, desc: add_material(self, perturb(dict(desc)))
    else:
        MODULE[name](core)
