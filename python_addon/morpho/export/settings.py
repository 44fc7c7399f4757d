"""Morpho's render settings (scene.morpho) plus Blender's own (film, threads) -> the dict that
Scene.render takes (docs/ARCHITECTURE.md, "Render settings").

Enum identifiers of scene.morpho are the core's own names; the item lists here are the single
source of the property enums (their order is stored in .blend files: append only).
"""

import os
import re

from .spectra import UPSAMPLING_METHODS as UPSAMPLING  # noqa: F401 (the render setting's items)
from .spectra import resolve_path

DEFAULT_TILE_SIZE = 32

MODES = (
    ("hybrid", "Hybrid", "Spectral work only where a spectral element needs it, RGB elsewhere "
     "(Dong et al. 2006)"),
    ("spectral", "Spectral", "Every colour upsampled to a spectrum: the full-spectral reference"),
    ("rgb", "RGB", "Spectral elements evaluated at three wavelengths (700, 546.1, 435.8 nm)"),
    ("rgb_integrated", "RGB Integrated", "Spectral reflectances integrated to RGB under D65 per "
     "shading point"),
)
REPRESENTATIONS = (
    ("sampled", "Sampled", "N bins over the wavelength range"),
    ("hero", "Hero", "N wavelengths drawn per camera sample (Wilkie et al. 2014)"),
    ("composite", "Composite", "Sun et al.'s M Fourier coefficients plus K spikes at the lights' "
     "emission lines"),
    ("auto", "Auto", "The core chooses (falls back to Sampled where the core cannot choose yet)"),
)
FALLBACK_REPRESENTATION = "sampled"
SPECTRAL_EXR_CONTENTS = (
    ("complete", "Whole Pixel", "Every pixel's whole spectrum: the spectral part plus the RGB part upsampled "
     "(Jakob-Hanika, as an illuminant); its XYZ equals Combined's"),
    ("spectral_part", "Spectral Part Only", "Only the spectral part of the hybrid colour: zero where the scene "
     "is RGB"),
)

INTEGRATORS = (
    ("PATH", "Path Tracing", "Unidirectional path tracing with next-event estimation and multiple "
     "importance sampling: global illumination, as Cycles"),
    ("WHITTED", "Whitted", "The paper's tracer: direct light and perfect specular reflection and "
     "refraction only (Dong et al. 2006, Table 1)"),
)
# Cycles 3.4's Light Paths defaults (scene.cycles), used while scene.morpho lacks a property.
LIGHT_PATH_DEFAULTS = {
    "integrator": "PATH", "max_bounces": 12, "diffuse_bounces": 4, "glossy_bounces": 4,
    "transmission_bounces": 12, "transparent_max_bounces": 8, "sample_clamp_direct": 0.0,
    "sample_clamp_indirect": 10.0,
}


def light_paths(morpho):
    """The core's light path keys (lowercase, as Cycles names them) from scene.morpho."""
    def get(name):
        return getattr(morpho, name, LIGHT_PATH_DEFAULTS[name])

    out = {"integrator": str(get("integrator")).lower()}
    for name in ("max_bounces", "diffuse_bounces", "glossy_bounces", "transmission_bounces",
                 "transparent_max_bounces"):
        out[name] = int(get(name))
    for name in ("sample_clamp_direct", "sample_clamp_indirect"):
        out[name] = float(get(name))
    return out


def world_map_resolution(world, default=1024):
    """The importance map width of a world that varies, from Cycles' World > Settings > Surface >
    Sampling: None -> 0 (the world is reached by BSDF sampling only), Manual -> its Map
    Resolution, Automatic (the default) -> 1024, Cycles' default resolution."""
    cycles = getattr(world, "cycles", None) if world is not None else None
    method = getattr(cycles, "sampling_method", "AUTOMATIC")
    if method == "NONE":
        return 0
    if method == "MANUAL":
        return max(int(getattr(cycles, "sample_map_resolution", default)), 4)
    return default


def spectral_exr_path(template, base_dir, frame, layer=""):
    """The spectral EXR file of one frame, or None when no path is set.

    As Blender's output path: '//' is the .blend file's folder, a run of '#' is the frame number
    zero-padded to its length, and without '#' four digits are added (before '.exr'); '.exr' is
    appended when missing. `layer` (the view layer, when a scene renders several) is added
    before the frame number so that layers do not overwrite each other."""
    template = template.strip()
    if not template:
        return None
    path = resolve_path(template, base_dir)
    if not path.lower().endswith(".exr"):
        path += ".exr"
    stem, extension = path[:-4], path[-4:]
    if "#" not in os.path.basename(stem):
        stem += "####"
    if layer:
        head, tail = os.path.split(stem)
        first = tail.find("#")
        stem = os.path.join(head, f"{tail[:first]}{layer}_{tail[first:]}")
    runs = list(re.finditer(r"#+", stem))
    last = runs[-1]
    stem = stem[:last.start()] + f"{frame:0{len(last.group())}d}" + stem[last.end():]
    return stem + extension


def spectral_exr_layer(render, view_layers, layer_name):
    """The name the spectral EXR files of view layer `layer_name` carry: '' unless the scene
    renders several layers (then each layer writes its own file). `render`: scene.render."""
    rendered = [layer for layer in view_layers if layer.use]
    if render.use_single_layer or len(rendered) < 2:
        return ""
    return layer_name


def render_settings(morpho, render, frame=1, base_dir=None, layer=""):
    """`morpho`: the scene's MorphoRenderSettings; `render`: its RenderSettings.

    threads 0 follows Blender's Performance > Threads, which also honours `blender -t N`. Rows
    come back in Blender's order (row 0 at the bottom). With Animated Seed the frame is part of
    every pixel's seed (as Cycles' "animated seed" offsets its seed by the frame), else frame 0."""
    threads = int(morpho.threads) if morpho.threads > 0 else int(render.threads)
    settings = {
        "samples": int(morpho.samples),
        "max_depth": int(morpho.max_depth),
        "threads": threads,
        "transparent": bool(render.film_transparent),
        "tile_size": DEFAULT_TILE_SIZE,
        "filter_width": float(morpho.filter_width),
        "seed": int(morpho.seed),
        "texture_memory_mb": float(getattr(morpho, "texture_memory_mb", 1024.0)),
        "frame": int(frame) if morpho.use_animated_seed else 0,
        "rows_bottom_up": True,
        "mode": morpho.mode,
        "upsampling": morpho.upsampling,
        "spectral": {
            "representation": morpho.representation,
            "samples": int(morpho.spectral_samples),
            "fourier_terms": int(morpho.fourier_terms),
            "max_spikes": int(morpho.max_spikes),
            "lambda_min_nm": float(morpho.lambda_min_nm),
            "lambda_max_nm": float(morpho.lambda_max_nm),
        },
    }
    settings.update(light_paths(morpho))
    path = spectral_exr_path(morpho.spectral_exr, base_dir, frame, layer)
    if path:
        settings["spectral_exr"] = path
        settings["spectral_exr_content"] = morpho.spectral_exr_content
    return settings


# Viewport > Pixel Size, as Cycles' preview_pixel_size: AUTO follows the interface's pixel size
# (2 on high-DPI screens), so the viewport renders one sample per physical pixel block.
PIXEL_SIZES = (
    ("AUTO", "Automatic", "Follow the interface's resolution scale (2 on high-DPI displays)"),
    ("1", "1x", "Render at full viewport resolution"),
    ("2", "2x", "Render at 50% viewport resolution"),
    ("4", "4x", "Render at 25% viewport resolution"),
    ("8", "8x", "Render at 12.5% viewport resolution"),
)


def viewport_pixel_size(setting, system_pixel_size=1.0):
    """The final resolution divider of the viewport render."""
    if setting == "AUTO":
        return max(1, int(round(system_pixel_size)))
    return int(setting)


def viewport_render_settings(morpho, render, region=None, frame=1, world=None):
    """The render settings of the Rendered viewport: the final render's (at `frame`, for the
    Animated Seed; the importance map of `world` at its Sampling resolution), with the viewport's
    sample count, no output files, and the render border as a region (core pixels, rows from the
    top) or None."""
    settings = render_settings(morpho, render, frame=frame)
    settings["world_map_resolution"] = world_map_resolution(world)
    settings.pop("spectral_exr", None)
    settings["samples"] = int(morpho.preview_samples)
    if region is not None:
        settings["region"] = list(region)
    return settings


def settings_problems(settings):
    """Settings the core would reject, as messages (the UI's limits prevent most)."""
    spectral = settings["spectral"]
    if not spectral["lambda_min_nm"] < spectral["lambda_max_nm"]:
        return [f"the wavelength range {spectral['lambda_min_nm']:g}-{spectral['lambda_max_nm']:g} nm "
                "is empty: Minimum must be below Maximum (Render > Spectral)"]
    return []


def with_supported_representation(settings, accepts_auto):
    """`settings` with "auto" replaced by sampled when the core does not take it yet, and the
    warning to give (or None)."""
    spectral = settings["spectral"]
    if spectral["representation"] != "auto" or accepts_auto:
        return settings, None
    changed = dict(settings, spectral=dict(spectral, representation=FALLBACK_REPRESENTATION))
    return changed, ("this morpho_core does not choose a spectral representation itself yet "
                     "('auto'); rendering with Sampled")
