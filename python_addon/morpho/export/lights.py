"""Blender lights -> Morpho light dicts, in Blender's own units (docs/ARCHITECTURE.md).

Reads only plain attributes of the light datablock (bpy.types.Light or a stand-in with the same
fields), so it is tested without Blender. The core converts the units as Cycles does.

A light is an SPD light (its "spectrum") when a Spectrum node is linked into its Emission's
Color, or when its Color Source (light.morpho) is Spectrum. The core normalises the spectrum
to luminance 1, so Power and the Emission strength keep Blender's units and the sun is the
paper's parallel light with a CIE illuminant's SPD (Dong et al. 2006).
"""

import numpy as np

from .shader_graph import Factor, ShaderGraph
from .world import EMITTER_CONVERTERS, emitter_spectrum, luminance, radiance_of

AREA_SHAPES = ("SQUARE", "RECTANGLE", "DISK", "ELLIPSE")


def light_tint(name, graph, settings=None, base_dir=None):
    """A light's node tree (graph, or None without nodes) and plain Morpho settings
    (color_source, spectrum) -> (RGB factor, spectrum dict or None, warnings).

    Cycles multiplies the light by its Emission shader's colour × strength: that is the RGB
    factor; with a spectrum only its luminance scales the light."""
    graph = dict(graph) if graph is not None else {"output": None, "nodes": {}}
    graph.setdefault("base_dir", base_dir)
    reader = ShaderGraph(graph, f"Light '{name}'")
    if graph.get("output") is None and not graph["nodes"]:
        terms = [([1.0, 1.0, 1.0], Factor(1.0), None)]
    else:
        terms = reader.shader_elements(reader.surface_link(), 1.0, EMITTER_CONVERTERS)
    tint = radiance_of(terms)
    spectrum = emitter_spectrum(terms, settings, reader)
    return tint, spectrum, reader.warnings.messages


def node_tree_tint(name, graph):
    """RGB factor of a light's node tree -> ([r, g, b], warnings) (see light_tint)."""
    tint, _, warnings = light_tint(name, graph)
    return tint, warnings


def light_desc(light, matrix, tint=(1.0, 1.0, 1.0), spectrum=None):
    """One light dict. `matrix` is world-from-light (4x4, row-major); `tint` the node tree
    factor; `spectrum` a spectrum dict (export/spectra.py) or None."""
    if spectrum is None:
        color = [float(c) * float(t) for c, t in zip(light.color, tint)]
        scale = 1.0
    else:
        color, scale = [1.0, 1.0, 1.0], max(luminance(tint), 0.0)
    desc = {"type": light.type, "matrix": np.asarray(matrix, dtype=np.float64).reshape(4, 4),
            "color": color}
    if spectrum is not None:
        desc["spectrum"] = spectrum
    if light.type == "SUN":
        desc.update(strength=float(light.energy) * scale, angle=float(light.angle))
    elif light.type == "POINT":
        desc.update(energy=float(light.energy) * scale, radius=float(light.shadow_soft_size))
    elif light.type == "SPOT":
        desc.update(energy=float(light.energy) * scale, radius=float(light.shadow_soft_size),
                    spot_size=float(light.spot_size), spot_blend=float(light.spot_blend))
    elif light.type == "AREA":
        shape = light.shape if light.shape in AREA_SHAPES else "SQUARE"
        size_y = light.size_y if shape in ("RECTANGLE", "ELLIPSE") else light.size
        desc.update(energy=float(light.energy) * scale, shape=shape, size=float(light.size),
                    size_y=float(size_y))
    else:
        raise ValueError(f"unknown light type {light.type!r}")
    return desc
