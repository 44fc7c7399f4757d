"""Blender's world (as a plain node graph, or its colour) -> Morpho's world dict, and the
spectrum of an emitter (world or light) shared with export/lights.py.

The world is colour × strength of the Background (or Emission) shaders reaching the World
Output's Surface, through Mix and Add Shader nodes. Constant, it is a uniform background; when a
texture or other node drives a colour, strength or mix factor (an Environment Texture, a
gradient from Texture Coordinate) it is a shader program evaluated per direction: the dict gets
"program" and "radiance" (the program's slot of colour × strength summed over backgrounds).
A light's node tree stays constant (EMITTER_CONVERTERS). It is spectral when a
Spectrum node is linked into a Background's Color, or when its Color Source (world.morpho) is
Spectrum: the spectrum gives the colour, the node tree's radiance keeps giving the brightness
(its luminance), as for SPD lights (docs/ARCHITECTURE.md).
"""

from .morpho_nodes import linked_spectrum
from .shader_compiler import FLOAT, Linked
from .shader_graph import LUMINANCE_REC709, Factor, ShaderGraph, with_mix_and_add
from .spectra import spectrum_from_params


def _constant_background(graph, node, factor, depth):
    spectrum = linked_spectrum(graph, node, "Color")
    color = [1.0, 1.0, 1.0] if spectrum is not None else graph.color(node, "Color")
    return [(color, Factor(factor.scale * graph.value(node, "Strength")), spectrum)]


def _background(graph, node, factor, depth):
    spectrum = linked_spectrum(graph, node, "Color")
    color = [1.0, 1.0, 1.0] if spectrum is not None else graph.color_input(node, "Color")
    return [(color, graph.times(factor, graph.value_input(node, "Strength")), spectrum)]


# Each term: (colour or Linked, strength Factor, spectrum dict or None).
WORLD_CONVERTERS = with_mix_and_add({"BACKGROUND": _background, "EMISSION": _background})
EMITTER_CONVERTERS = with_mix_and_add({"BACKGROUND": _constant_background, "EMISSION": _constant_background})


def _varies(terms):
    return any(isinstance(color, Linked) or strength.slot is not None for color, strength, _ in terms)


def radiance_of(terms):
    return [sum(color[i] * strength.scale for color, strength, _ in terms) for i in range(3)]


def _program_world(reader, terms):
    """The world dict of a world whose radiance varies per direction: one vector slot holding
    sum(colour × strength) over its backgrounds."""
    compiler, builder = reader.compiler, reader.compiler.builder
    zero = builder.constant([0.0, 0.0, 0.0])
    total = None
    for color, strength, spectrum in terms:
        if spectrum is not None:
            reader.warn("a Spectrum node in a world whose other backgrounds vary per direction is taken as white")
        color_slot = color.slot if isinstance(color, Linked) else builder.constant(color)
        scale = reader.times(Factor(1.0, strength.slot), strength.scale) if strength.slot is not None else strength
        scale_slot = builder.constant([scale.scale]) if scale.slot is None else reader.times(
            Factor(1.0, scale.slot), Linked(builder.constant([scale.scale]), FLOAT)).slot
        term = builder.allocate([0.0, 0.0, 0.0])
        compiler.emit("vector_math", 13, color_slot, zero, zero, scale_slot, -1, term)  # SCALE
        if total is not None:
            summed = builder.allocate([0.0, 0.0, 0.0])
            compiler.emit("vector_math", 0, total, term, zero, builder.constant([0.0]), -1, summed)  # ADD
            term = summed
        total = term
    return {"color": [1.0, 1.0, 1.0], "strength": 1.0, "program": reader.program(), "radiance": total}


def luminance(rgb):
    return sum(w * c for w, c in zip(LUMINANCE_REC709, rgb))


def emitter_spectrum(terms, settings, reader):
    """The spectrum of a world or light: that of the first Spectrum node in its node tree, else
    the one of its Morpho settings ({"color_source", "spectrum"}) when Color Source is Spectrum,
    else None (RGB)."""
    node_spectra = [spectrum for _, _, spectrum in terms if spectrum is not None]
    if node_spectra:
        if len(node_spectra) > 1:
            reader.warn("several Spectrum nodes shine; only the first one's spectrum is used")
        return node_spectra[0]
    if not settings or settings.get("color_source") != "SPECTRUM":
        return None
    spectrum, warnings = spectrum_from_params(settings.get("spectrum", {}), reader.owner, reader.base_dir)
    reader.warnings.extend(warnings)
    rgb = radiance_of(terms)
    if spectrum is not None and max(rgb) - min(rgb) > 1e-6 * max(max(rgb), 1.0):
        reader.warn("its colour is replaced by its spectrum; only its brightness (luminance) is kept")
    return spectrum


def world_from_radiance(rgb):
    """World dict with colour = the radiance, strength 1 (black if nothing shines)."""
    rgb = [max(float(c), 0.0) for c in rgb[:3]]
    return {"color": rgb, "strength": 1.0 if max(rgb) > 0.0 else 0.0}


def _world_from_terms(reader, terms, settings, keep_single=True):
    spectrum = emitter_spectrum(terms, settings, reader)
    if spectrum is not None:
        strength = max(luminance(radiance_of(terms)), 0.0)
        desc = {"color": [1.0, 1.0, 1.0], "strength": strength}
        if strength > 0.0:
            desc["spectrum"] = spectrum
        return desc
    if keep_single and len(terms) == 1 and terms[0][1].scale >= 0.0:
        color, strength, _ = terms[0]
        return {"color": [max(c, 0.0) for c in color], "strength": strength.scale}
    return world_from_radiance(radiance_of(terms))


def world_from_graph(name, graph, settings=None):
    """A world node graph -> (world dict, warnings). One background keeps its colour and
    strength as the user set them; several add up into one radiance. `settings`: the world's
    plain Morpho settings (color_source, spectrum), or None."""
    reader = ShaderGraph(graph, f"World '{name}'")
    terms = reader.shader_elements(reader.surface_link(), 1.0, WORLD_CONVERTERS)
    if _varies(terms):
        return _program_world(reader, terms), reader.warnings.messages
    return _world_from_terms(reader, terms, settings), reader.warnings.messages


def world_from_color(color, settings=None, name="World", base_dir=None):
    """A world without nodes: its colour at strength 1, as Cycles renders it -> (dict, warnings)."""
    reader = ShaderGraph({"base_dir": base_dir}, f"World '{name}'")
    terms = [([float(c) for c in color[:3]], Factor(1.0), None)]
    return _world_from_terms(reader, terms, settings, keep_single=False), reader.warnings.messages


def black_world():
    return {"color": [0.0, 0.0, 0.0], "strength": 0.0}
