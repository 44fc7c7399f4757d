"""Morpho's own shader nodes (nodes/), as plain graph nodes -> spectral material elements.

Each node's export is a pure function of its plain properties (export/blender_props.py reads
them) and its input values; the converters below plug them into the shader-graph walk of
export/shader_graph.py, so Thin Film and Spectral Conductor also work through Mix and Add
Shader. Node types are the nodes' bl_idname.

Plain properties:
    Thin Film:  {"layers": [{"material": "Au", "n": 1.5, "k": 0.0, "thickness_nm": 500.0}],
                 "substrate": "Cu", "substrate_n": 1.5, "substrate_k": 0.0, "ambient_n": 1.0}
    Conductor:  {"material": "Au", "n": 0.2, "k": 3.0}
    Spectrum:   the MorphoSpectrum settings of export/spectra.py, as the node's own properties
"""

import math

from .shader_graph import SPECTRUM_NODE, Factor, Linked, apply_factor, bind
from .spectra import spectrum_from_params

THIN_FILM_NODE = "MorphoNodeThinFilm"
CONDUCTOR_NODE = "MorphoNodeConductor"
MATERIAL_NODE = "MorphoNodeMaterial"

CONSTANT = "CONSTANT"
# Measured optical constants of the core (morpho_core.nk_names()), in enum item order: Blender
# stores the item number, so items are only appended.
NK_MATERIALS = (
    (CONSTANT, "Constant n, k", "A wavelength-independent complex index n + ik"),
    ("Au", "Gold", "Johnson & Christy 1972"),
    ("Ag", "Silver", "Johnson & Christy 1972"),
    ("Cu", "Copper", "Johnson & Christy 1972"),
    ("Al", "Aluminium", "Rakic 1995"),
    ("water", "Water", "Hale & Querry 1973"),
    ("SiO2", "Fused Silica (SiO2)", "Malitson 1965"),
    ("TiO2", "Titanium Dioxide (TiO2)", "ALD film, Siefke et al. 2016"),
    ("MgF2", "Magnesium Fluoride (MgF2)", "ordinary ray, Dodge 1984"),
    ("chitin", "Chitin", "Leertouwer et al. 2011"),
    ("TiO2_rutile_o", "Rutile TiO2 (ordinary)", "ordinary ray, DeVore 1951"),
    ("TiO2_rutile_e", "Rutile TiO2 (extraordinary)", "extraordinary ray, DeVore 1951"),
    ("MgF2_o", "MgF2 (ordinary)", "ordinary ray, Dodge 1984"),
    ("MgF2_e", "MgF2 (extraordinary)", "extraordinary ray, Dodge 1984"),
)
CONDUCTORS = (CONSTANT, "Au", "Ag", "Cu", "Al")

# The core's limit on film layers (bindings/spectrum_desc.cpp); tests/python check they agree.
MAX_FILM_LAYERS = 256


def nk_value(material, n, k):
    """A layer's, substrate's or conductor's index in the core's form: the measured material's
    name, or the constant n (+ ik when absorbing)."""
    if material != CONSTANT:
        return material
    return complex(n, k) if k != 0.0 else float(n)


def _constant_index(what, n, k, warn):
    """Checks a constant n, k: n must be positive and finite, k >= 0 (absorption)."""
    if not (math.isfinite(n) and math.isfinite(k)):
        warn(f"{what} has a non-finite n or k")
        return None
    if n <= 0.0:
        warn(f"{what} has n = {n:g}; a refractive index must be positive")
        return None
    if k < 0.0:
        warn(f"{what} has k = {k:g} < 0 (gain); using k = 0")
        k = 0.0
    return n, k


def _index(what, material, n, k, warn):
    if material == CONSTANT:
        checked = _constant_index(what, float(n), float(k), warn)
        return None if checked is None else nk_value(CONSTANT, *checked)
    return material


def thin_film_element(params, thickness_scale, roughness, warn, weight=1.0):
    """Thin Film node -> a thin_film element (or None, with a warning, when it cannot render).

    Layers are listed from the ambient side down to the substrate, thicknesses in nm; the whole
    stack is scaled by `thickness_scale` (the core's "thickness_scale"). A zero-thickness layer
    changes nothing (the interface equations reduce to the bare one) and warns, a negative one
    is left out."""
    layers = []
    entries = list(params.get("layers", ()))
    if len(entries) > MAX_FILM_LAYERS:
        warn(f"has {len(entries)} layers; Morpho supports at most {MAX_FILM_LAYERS}: the film is left out")
        return None
    for number, layer in enumerate(entries, start=1):
        thickness = float(layer.get("thickness_nm", 0.0))
        what = f"layer {number}"
        if not math.isfinite(thickness) or thickness < 0.0:
            warn(f"{what} has a negative or non-finite thickness ({thickness:g} nm) and is left out")
            continue
        if thickness == 0.0:
            warn(f"{what} has zero thickness and has no effect")
        n = _index(what, layer.get("material", CONSTANT), layer.get("n", 1.5), layer.get("k", 0.0), warn)
        if n is None:
            warn(f"{what} is left out")
            continue
        layers.append({"n": n, "thickness_nm": thickness})
    if not entries:
        warn("has no layers: it renders as the bare substrate")
    substrate = _index("the substrate", params.get("substrate", CONSTANT), params.get("substrate_n", 1.5),
                       params.get("substrate_k", 0.0), warn)
    if substrate is None:
        warn("the film is left out")
        return None
    ambient = float(params.get("ambient_n", 1.0))
    if not (math.isfinite(ambient) and ambient > 0.0):
        warn(f"ambient index {ambient:g} must be positive; using 1")
        ambient = 1.0
    if not (math.isfinite(thickness_scale) and thickness_scale >= 0.0):
        warn(f"Thickness Scale {thickness_scale:g} must not be negative; using 0 (the bare substrate)")
        thickness_scale = 0.0
    element = {"type": "thin_film", "layers": layers, "substrate": substrate, "ambient": ambient,
               "roughness": min(max(roughness, 0.0), 1.0), "thickness_scale": thickness_scale}
    if weight != 1.0:
        element["weight"] = weight
    return element


def conductor_element(params, roughness, warn, weight=1.0):
    """Spectral Conductor node -> a conductor element (measured or constant n, k)."""
    n = _index("the conductor", params.get("material", "Au"), params.get("n", 0.2), params.get("k", 3.0), warn)
    if n is None:
        warn("it is left out")
        return None
    element = {"type": "conductor", "n": n, "roughness": min(max(roughness, 0.0), 1.0)}
    if weight != 1.0:
        element["weight"] = weight
    return element


def spectral_diffuse_element(reflectance, weight=1.0, source=None):
    """A Morpho Material's Reflectance; `source` (Linked): the per-hit RGB of a From RGB spectrum."""
    element = {"type": "spectral_diffuse", "reflectance": reflectance}
    if source is not None:
        bind(element, "color", source)
    if weight != 1.0:
        element["weight"] = weight
    return element


# The Spectrum node's input that drives its From RGB colour per hit (nodes/spectrum.py).
SPECTRUM_COLOR_INPUT = "Color"


def linked_spectrum(graph, node, input_id, per_hit=False):
    """The spectrum dict of a Spectrum node linked into `input_id`, or None (also when the
    node's settings are unusable, with a warning). See linked_spectrum_source for `per_hit`."""
    return linked_spectrum_source(graph, node, input_id, per_hit)[0]


def linked_spectrum_source(graph, node, input_id, per_hit=True):
    """(spectrum dict or None, Linked or None) of a Spectrum node linked into `input_id`.

    When the Spectrum node's Color input is linked (an Image Texture, any colour node) and its
    source is From RGB, the second value is that colour as a program slot: the element binds it
    ("inputs": {"color": slot}) beside the {"kind": "rgb"} spectrum, and the core upsamples the
    hit's colour to a reflectance there (Jakob-Hanika table; core/render/material.h Tint::per_hit).
    per_hit=False (world, lights, emission): the link is not evaluated; the node's own colour is
    used, with a warning."""
    link = graph.link(node, input_id)
    source = None if link is None else graph.nodes.get(link["node"])
    if source is None or source["type"] != SPECTRUM_NODE:
        return None, None
    name = link["node"]
    owner = f"{graph.owner}: Spectrum node '{name}'"
    params = source.get("properties", {})
    desc, warnings = spectrum_from_params(params, owner, graph.base_dir)
    for text in warnings:
        graph.warnings.add(text)
    if desc is None or graph.link(name, SPECTRUM_COLOR_INPUT) is None:
        return desc, None
    say = lambda text: graph.warnings.add(f"{owner}: {text}")  # noqa: E731
    if params.get("source", "ILLUMINANT") != "RGB":
        say("its Color input is linked but its source is not From RGB; the link is ignored")
        return desc, None
    if not per_hit:
        say("a linked Color is evaluated per hit only on a reflectance (a BSDF's Color, Morpho Material's "
            "Reflectance); here the node's own colour is used")
        return desc, None
    color = graph.color_input(name, SPECTRUM_COLOR_INPUT)
    if not isinstance(color, Linked):
        return desc, None  # linked to a constant (an RGB node): the node's colour is that constant
    if desc.get("method") != "jakob_hanika":
        say("a linked Color is upsampled per hit by Jakob-Hanika (Sun's method is too slow per hit)")
    if desc.get("type") != "reflectance":
        say("a linked Color is upsampled per hit as a reflectance (the input takes a reflectance)")
    desc = dict(desc, method="jakob_hanika", type="reflectance")
    return desc, color


def _node_warn(graph, node):
    return lambda text: graph.warn(f"node {graph.describe(node)} {text}")


def _per_hit_weight(element, factor):
    """A linked Mix factor on the way to a Morpho element: its per-hit weight input."""
    if element is not None and isinstance(factor, Factor) and factor.slot is not None:
        apply_factor(element, Factor(1.0, factor.slot))
    return [] if element is None else [element]


def _scale(factor):
    return factor.scale if isinstance(factor, Factor) else factor


def _linked_inputs(graph, node, names):
    """{element key: Linked} for the node's inputs a texture (or any compiled node) drives, and
    the constants of the others (element key: value)."""
    constants, linked = {}, {}
    for key, name in names.items():
        value = graph.value_input(node, name)
        (linked if isinstance(value, Linked) else constants)[key] = value
    return constants, linked


def _bind_all(element, linked):
    """A Thin Film's or Conductor's linked inputs as per-hit inputs (Thickness Scale: the layers'
    thicknesses times the value at each hit, spatially varying iridescence as glTF's
    KHR_materials_iridescence thickness texture; Roughness: the lobe's roughness)."""
    if element is not None:
        for key, value in linked.items():
            bind(element, key, value)
    return element


def _thin_film(graph, node, factor, depth):
    constants, linked = _linked_inputs(graph, node, {"thickness_scale": "Thickness Scale", "roughness": "Roughness"})
    element = thin_film_element(graph.nodes[node].get("properties", {}), constants.get("thickness_scale", 1.0),
                                constants.get("roughness", 0.5), _node_warn(graph, node), _scale(factor))
    return _per_hit_weight(_bind_all(element, linked), factor)


def _conductor(graph, node, factor, depth):
    constants, linked = _linked_inputs(graph, node, {"roughness": "Roughness"})
    element = conductor_element(graph.nodes[node].get("properties", {}), constants.get("roughness", 0.5),
                                _node_warn(graph, node), _scale(factor))
    return _per_hit_weight(_bind_all(element, linked), factor)


def _morpho_material(graph, node, factor, depth, converters):
    """Morpho Material: the elements of its Shader input (RGB BSDFs, typically) plus those of its
    Spectral input plus a spectral diffuse element of its Reflectance spectrum (Dong et al.
    2006: a material is a sum of RGB and spectral elements)."""
    elements = []
    for input_id in ("Shader", "Spectral"):
        elements += graph.shader_elements(graph.link(node, input_id), factor, converters, depth)
    reflectance, source = linked_spectrum_source(graph, node, "Reflectance")
    if reflectance is not None:
        elements += _per_hit_weight(spectral_diffuse_element(reflectance, _scale(factor), source), factor)
    if not any(graph.link(node, i) for i in ("Shader", "Spectral", "Reflectance")):
        graph.warn(f"node {graph.describe(node)} has nothing connected to its inputs; it renders black")
    return elements


def with_morpho_nodes(converters):
    """Adds the Morpho nodes to a material converter table (after with_mix_and_add, so that the
    Morpho Material recurses through the complete table)."""
    table = converters
    table[THIN_FILM_NODE] = _thin_film
    table[CONDUCTOR_NODE] = _conductor
    table[MATERIAL_NODE] = lambda g, n, f, d: _morpho_material(g, n, f, d, table)
    return table


def _plain_index(n):
    """A core index (name, float or complex) -> (material, n, k) of the node's properties."""
    names = {identifier for identifier, _, _ in NK_MATERIALS}
    if isinstance(n, str):
        if n not in names:
            raise ValueError(f"the optical constants '{n}' have no Thin Film menu entry")
        return n, 1.5, 0.0
    n = complex(n)
    return CONSTANT, n.real, n.imag


def film_from_preset(preset):
    """morpho_core.thin_film_preset(name) -> the Thin Film node's plain properties (layers,
    substrate, ambient), so that loading a preset fills the layer list the user then edits."""
    layers = []
    for n, thickness_nm in preset["layers"]:
        material, real, imag = _plain_index(n)
        layers.append({"material": material, "n": real, "k": imag, "thickness_nm": float(thickness_nm)})
    substrate, substrate_n, substrate_k = _plain_index(preset["substrate"])
    return {"layers": layers, "substrate": substrate, "substrate_n": substrate_n,
            "substrate_k": substrate_k, "ambient_n": complex(preset.get("ambient", 1.0)).real}
