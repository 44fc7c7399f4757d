"""Blender materials (as plain node graphs) -> Morpho material dicts (lists of elements).

A Morpho material is the sum of its elements (Dong et al. 2006, section 3). Supported nodes:
Principled BSDF, Diffuse, Glossy, Anisotropic (as Glossy), Glass, Emission, Transparent,
Translucent, Mix Shader and Add Shader, plus Morpho's own nodes (export/morpho_nodes.py: Thin Film, Spectral Conductor, Morpho
Material, and a Spectrum on a BSDF's Color, which makes that element spectral). The Principled
mapping follows Cycles' Principled v1 (intern/cycles/kernel/svm/closure.h) and is documented
with its derivation in docs/BLENDER.md.

Inputs linked to texture, colour, vector and input nodes (Image Texture, Noise, Color Ramp,
Math, ...) are compiled into the material's shader program (export/shader_compiler.py): the
element keeps a neutral constant and names the program slot in its "inputs" ({"color": slot,
"roughness": slot, "weight": slot}); the material's "program" and "normal" (a linked Normal
input) go with it. The core evaluates them per hit (core/shading/material_inputs.h).

Each element carries a `weight` (the Mix Shader factors and Principled's lobe weights); for
diffuse it is the contract's `weight`, for the others an optional multiplier applied after the
Fresnel term, omitted when it is 1. A linked Mix factor adds a per-hit "weight" input.
"""

import math

from .morpho_nodes import linked_spectrum_source, with_morpho_nodes
from .node_ops import geometry_output, radial_tangent
from .shader_compiler import FLOAT, VECTOR, Linked
from .shader_graph import LUMINANCE_REC709, Factor, ShaderGraph, apply_factor, bind, with_mix_and_add

# Cycles ignores closures weaker than this (CLOSURE_WEIGHT_CUTOFF).
WEIGHT_CUTOFF = 1e-5

DEFAULT_GREY = [0.8, 0.8, 0.8]


def _clamp01(x):
    return min(max(x, 0.0), 1.0)


def _non_negative(rgb):
    return [max(c, 0.0) for c in rgb]


def _reflectance(rgb):
    """A reflectance colour within [0, 1]: the core rejects one above 1 (as it rejects a
    spectral reflectance above 1); the converters warn where they clamp (_clamped_tint)."""
    return [_clamp01(c) for c in rgb]


def _lerp(a, b, t):
    return [x + (y - x) * t for x, y in zip(a, b)]


def _as_factor(weight):
    return weight if isinstance(weight, Factor) else Factor(weight)


def _weighted(element, weight):
    return apply_factor(element, _as_factor(weight))


def _color(element, color):
    value = bind(element, "color", color)
    return value if isinstance(color, Linked) else _non_negative(value)


def _reflectance_color(element, color):
    """A reflectance: a constant colour is clamped to [0, 1] (the callers warn), a linked one is
    evaluated per hit."""
    value = bind(element, "color", color)
    return value if isinstance(color, Linked) else _reflectance(value)


def diffuse_element(color, weight):
    element = {"type": "diffuse"}
    element["color"] = _reflectance_color(element, color)
    return apply_factor(element, _as_factor(weight), always=True)


def principled_diffuse_element(color, roughness, weight):
    """The Principled BSDF's diffuse: Burley's, with the retro-reflection of its roughness
    (core/render/bsdf/principled_diffuse.h), as Cycles 3.4's principled diffuse closure."""
    element = {"type": "principled_diffuse"}
    element["color"] = _color(element, color)
    element["roughness"] = _clamp01(bind(element, "roughness", roughness))
    return apply_factor(element, _as_factor(weight), always=True)


def sheen_element(color, weight):
    """The Principled BSDF's sheen (core/render/bsdf/sheen.h); its colour is the sheen weight."""
    element = {"type": "sheen"}
    element["color"] = _color(element, color)
    return _weighted(element, weight)


def clearcoat_element(roughness, weight, coat):
    """The Principled BSDF's clearcoat (core/render/bsdf/clearcoat.h, Cycles 3.4's): GTR1 with
    alpha = roughness², dielectric Fresnel at IOR 1.5; weight the closure weight (the
    Principled's mix weight, the coat's Glossy Color as Cycles files it), "clearcoat" the coat
    0.25 · Clearcoat (a float or Linked): the lobe reflects weight × coat."""
    element = {"type": "clearcoat"}
    element["roughness"] = _clamp01(bind(element, "roughness", roughness))
    element["clearcoat"] = bind(element, "clearcoat", coat)
    return _weighted(element, weight)


def translucent_element(color, weight):
    """Blender's Translucent BSDF: Lambertian transmission (core/render/bsdf/translucent.h)."""
    element = {"type": "translucent"}
    element["color"] = _color(element, color)
    return _weighted(element, weight)


def glossy_element(color, roughness, fresnel, weight, ior=1.5):
    element = {"type": "glossy"}
    element["color"] = _reflectance_color(element, color)
    element["roughness"] = _clamp01(bind(element, "roughness", roughness))
    element["fresnel"] = fresnel
    if fresnel in ("dielectric", "principled_v1"):
        element["ior"] = ior
    return _weighted(element, weight)


def mirror_element(color, weight):
    element = {"type": "mirror"}
    element["color"] = _reflectance_color(element, color)
    return _weighted(element, weight)


def glass_element(color, ior, weight):
    element = {"type": "glass"}
    element["color"] = _reflectance_color(element, color)
    element["ior"] = max(ior, 1e-5)
    return _weighted(element, weight)


def principled_glass_element(color, ior, roughness, transmission_roughness, weight, specular_tint=0.0):
    """The Principled BSDF's transmission as Cycles 3.4 builds it: reflection with Roughness,
    refraction with 1 - (1 - Roughness)(1 - Transmission Roughness)
    (core/render/bsdf/principled_glass.h); both 0: smooth glass. Specular Tint colours the
    reflection towards the base colour (cspec0 = lerp(1, base, tint), Fresnel-blended per
    microfacet: core/render/bsdf/fresnel_tint.h)."""
    element = glass_element(color, ior, weight)
    if specular_tint > 0.0:
        element["specular_tint"] = _clamp01(specular_tint)
    roughness, transmission_roughness = _clamp01(roughness), _clamp01(transmission_roughness)
    refraction = 1.0 - (1.0 - roughness) * (1.0 - transmission_roughness)
    if roughness > 0.0 or refraction > 0.0:
        element["roughness"] = roughness
        element["refraction_roughness"] = refraction
    return element


def emission_element(color, strength):
    """strength: a number or a Factor (a linked Strength or Mix factor makes it per hit)."""
    element = {"type": "emission"}
    element["color"] = _color(element, color)
    factor = _as_factor(strength)
    element["strength"] = factor.scale
    return apply_factor(element, Factor(1.0, factor.slot))


def transparent_element(color, weight):
    """Blender's Transparent BSDF: light passes straight through times the colour."""
    element = {"type": "transparent"}
    element["color"] = _color(element, color)
    return _weighted(element, weight)


def _transparent(graph, node, factor, depth):
    return [transparent_element(graph.color_input(node, "Color"), factor)]


def _translucent(graph, node, factor, depth):
    graph.normal_input(node)
    color, spectrum = _tint(graph, node)
    return [_spectral(translucent_element(color, factor), spectrum)]


def _spectral(element, spectrum):
    """An element whose colour is a spectrum (a Spectrum node on its Color input)."""
    if spectrum is not None:
        del element["color"]
        element["spectrum"] = spectrum
    return element


def _warn_above_one(graph, node, input_id, rgb):
    if max(rgb) > 1.0:
        graph.warn(f"node {graph.describe(node)}: {input_id} {max(rgb):g} is above 1 and is clamped to 1 "
                   "(a surface cannot reflect more light than reaches it)")


def _tint(graph, node, per_hit=True):
    """(colour or Linked, spectrum or None) of a BSDF's Color input. A Spectrum node whose From RGB
    colour is linked gives (Linked, its spectrum): the element is spectral with that colour
    upsampled per hit (export/morpho_nodes.linked_spectrum_source)."""
    spectrum, source = linked_spectrum_source(graph, node, "Color", per_hit)
    if spectrum:
        return (source if source is not None else [1.0, 1.0, 1.0]), spectrum
    color = graph.color_input(node, "Color")
    if not isinstance(color, Linked):
        _warn_above_one(graph, node, "Color", color)
    return color, None


def _constant_value(graph, node, input_id, consequence):
    """A float input Morpho takes as a constant: a linked one warns and uses its own value."""
    if graph.link(node, input_id) is not None and graph.is_program_input(node, input_id):
        name = graph.nodes[node]["inputs"][input_id]["name"]
        graph.warn(f"input '{name}' of node {graph.describe(node)} is linked; {consequence}")
        return graph.own_value(node, input_id)
    return graph.value(node, input_id)


def _diffuse(graph, node, factor, depth):
    if not graph.is_program_input(node, "Roughness") and graph.value(node, "Roughness") > 0.0:
        graph.warn(f"node {graph.describe(node)}: Oren-Nayar roughness is not supported yet; "
                   "rendered as Lambertian")
    graph.normal_input(node)
    color, spectrum = _tint(graph, node)
    return [_spectral(diffuse_element(color, factor), spectrum)]


def _glossy(graph, node, factor, depth):
    graph.normal_input(node)
    color, spectrum = _tint(graph, node)
    if graph.prop(node, "distribution") == "SHARP":
        return [_spectral(mirror_element(color, factor), spectrum)]
    if graph.node_type(node) == "BSDF_ANISOTROPIC" and graph.value(node, "Anisotropy") != 0.0:
        graph.warn(f"node {graph.describe(node)}: anisotropy is not supported yet; rendered isotropic")
    roughness = graph.value_input(node, "Roughness")
    return [_spectral(glossy_element(color, roughness, "none", factor), spectrum)]


def _glass(graph, node, factor, depth):
    graph.normal_input(node)
    roughness = _constant_value(graph, node, "Roughness", "rough glass is not supported yet; rendered smooth")
    if graph.prop(node, "distribution") != "SHARP" and roughness > 0.0:
        graph.warn(f"node {graph.describe(node)}: rough glass is not supported yet; rendered smooth")
    color, spectrum = _tint(graph, node)
    ior = _constant_value(graph, node, "IOR", "a per-hit IOR is not supported yet; using its own value")
    return [_spectral(glass_element(color, ior, factor), spectrum)]


def _emission(graph, node, factor, depth):
    strength = graph.times(_as_factor(factor), graph.value_input(node, "Strength"))
    if strength.scale == 0.0:
        return []
    color, spectrum = _tint(graph, node, per_hit=False)
    return [_spectral(emission_element(color, strength), spectrum)]


# Cycles 3.4's "luminance approx." of the specular tint (svm_closure.h: m_cdlum).
SPECULAR_TINT_LUMINANCE = (0.3, 0.6, 0.1)


def principled_specular_f0(base_color, metallic, specular, specular_tint):
    """cspec0 of Principled v1's one specular lobe (Cycles 3.4 svm_closure.h):
    lerp(0.08 * specular * tint_colour, base_color, metallic), the tint colour being
    lerp(1, base_color / luminance(base_color), specular_tint) with Cycles' luminance
    approximation 0.3 r + 0.6 g + 0.1 b.

    Its Fresnel is Cycles' interpolate_fresnel_color ("principled_v1" in the core,
    core/render/material.h): cspec0 (1 - FH) + FH, FH the dielectric Fresnel of
    principled_specular_ior(specular) renormalised to run from 0 head-on to 1 at grazing. It is
    affine in cspec0, so this one lobe equals a dielectric lobe (weight 1 - metallic) plus a
    metallic one (cspec0 = base colour, weight metallic), both with the Specular's FH.
    """
    luminance = sum(w * c for w, c in zip(SPECULAR_TINT_LUMINANCE, base_color))
    hue = [c / luminance for c in base_color] if luminance > 0.0 else [1.0, 1.0, 1.0]
    tint = _lerp([1.0, 1.0, 1.0], hue, specular_tint)
    dielectric = [0.08 * specular * t for t in tint]
    return _lerp(dielectric, base_color, metallic)


def principled_specular_ior(specular):
    """The IOR Cycles gives the Principled specular (bsdf->ior = 2 / (1 - sqrt(0.08 specular)) - 1):
    the dielectric whose head-on reflectance is 0.08 · specular (specular 0.5: IOR 1.5)."""
    return 2.0 / (1.0 - math.sqrt(0.08 * min(max(specular, 0.0), 12.0))) - 1.0


def principled_sheen_color(base_color, sheen, sheen_tint, diffuse_weight):
    """Cycles 3.4's sheen closure weight (svm_closure.h): sheen · diffuse weight ·
    lerp(1, base_color / luminance(base_color), sheen_tint)."""
    luminance = sum(w * c for w, c in zip(LUMINANCE_REC709, base_color))
    hue = [c / luminance for c in base_color] if luminance > 0.0 else [1.0, 1.0, 1.0]
    return [sheen * diffuse_weight * t for t in _lerp([1.0, 1.0, 1.0], hue, sheen_tint)]


def principled_elements(params, factor=1.0):
    """Principled BSDF v1 parameters (a dict keyed by Blender's input names) -> elements.

    Burley diffuse (Cycles 3.4's principled diffuse with retro-reflection, roughness
    "Roughness"), weight (1 - metallic)(1 - transmission), colour lerp(base, subsurface colour,
    subsurface: subsurface scattering approximated by diffuse); sheen with
    principled_sheen_color(...) when Sheen > 0; one glossy lobe with Cycles' principled Fresnel,
    cspec0 = principled_specular_f0(...) and IOR principled_specular_ior(Specular), weight
    1 - transmission·(1 - metallic); glass with the base colour, weight
    transmission·(1 - metallic), its refraction rougher by Transmission Roughness (Cycles 3.4);
    clearcoat (Cycles 3.4's GTR1 coat, dielectric Fresnel at IOR 1.5),
    weight the mix weight with the coat 0.25·clearcoat, roughness "Clearcoat Roughness";
    emission colour × strength.
    The core's principled_v1 operation (core/shading/op_bsdf_inputs.cpp) computes the same
    per hit when inputs are linked.
    """
    factor = _as_factor(factor)
    base = _non_negative(params["Base Color"])
    metallic = _clamp01(params["Metallic"])
    transmission = _clamp01(params["Transmission"])
    subsurface = _clamp01(params["Subsurface"])
    roughness = _clamp01(params["Roughness"])

    diffuse_weight = (1.0 - metallic) * (1.0 - transmission)
    glass_weight = transmission * (1.0 - metallic)
    specular_weight = 1.0 - glass_weight
    elements = []
    if diffuse_weight > WEIGHT_CUTOFF:
        color = _lerp(base, _non_negative(params["Subsurface Color"]), subsurface)
        elements.append(principled_diffuse_element(color, roughness, factor * diffuse_weight))
        sheen = max(params["Sheen"], 0.0)
        if sheen > WEIGHT_CUTOFF:
            sheen_color = principled_sheen_color(base, sheen, _clamp01(params["Sheen Tint"]), diffuse_weight)
            elements.append(sheen_element(sheen_color, factor))
    specular = max(params["Specular"], 0.0)
    if specular_weight > WEIGHT_CUTOFF and specular + metallic > WEIGHT_CUTOFF:
        f0 = principled_specular_f0(base, metallic, specular, _clamp01(params["Specular Tint"]))
        elements.append(glossy_element(f0, roughness, "principled_v1", factor * specular_weight,
                                       principled_specular_ior(specular)))
    if glass_weight > WEIGHT_CUTOFF:
        elements.append(principled_glass_element(base, params["IOR"], roughness, params["Transmission Roughness"],
                                                 factor * glass_weight, _clamp01(params["Specular Tint"])))
    clearcoat = max(params["Clearcoat"], 0.0)
    if clearcoat > WEIGHT_CUTOFF:
        elements.append(clearcoat_element(params["Clearcoat Roughness"], factor, 0.25 * clearcoat))
    strength = factor * params["Emission Strength"]
    if strength.scale != 0.0 and max(params["Emission"]) > 0.0:
        elements.append(emission_element(params["Emission"], strength))
    return elements


_PRINCIPLED_COLORS = ("Base Color", "Subsurface Color", "Emission")
_PRINCIPLED_VALUES = ("Subsurface", "Metallic", "Specular", "Specular Tint", "Roughness",
                      "Anisotropic", "Sheen", "Sheen Tint", "Clearcoat", "Clearcoat Roughness", "IOR",
                      "Transmission", "Transmission Roughness", "Emission Strength", "Alpha")
# Inputs of the core's principled_v1 operation, in its argument order, with their kinds.
_PRINCIPLED_OP_INPUTS = (("Base Color", VECTOR), ("Subsurface", FLOAT), ("Subsurface Color", VECTOR),
                         ("Metallic", FLOAT), ("Specular", FLOAT), ("Specular Tint", FLOAT),
                         ("Roughness", FLOAT), ("Transmission", FLOAT), ("Clearcoat", FLOAT))
_PRINCIPLED_OPTIONAL = {"Sheen Tint": 0.5}
# Inputs of the core's principled_sheen operation (the sheen colour per hit).
_PRINCIPLED_SHEEN_INPUTS = (("Base Color", VECTOR), ("Sheen", FLOAT), ("Sheen Tint", FLOAT),
                            ("Metallic", FLOAT), ("Transmission", FLOAT))
_PRINCIPLED_LINKABLE = tuple(key for key, _ in _PRINCIPLED_OP_INPUTS) + (
    "Emission", "Emission Strength", "Clearcoat Roughness", "Sheen", "Sheen Tint")


def _principled_params(graph, node):
    """The Principled inputs as constants (a linked one as its own value, for the checks)."""
    params = {}
    for key in _PRINCIPLED_COLORS + _PRINCIPLED_VALUES:
        if key not in graph.nodes[node]["inputs"] and key in _PRINCIPLED_OPTIONAL:
            params[key] = _PRINCIPLED_OPTIONAL[key]  # a hand-made graph without it: Blender's default
            continue
        if graph.is_program_input(node, key):
            params[key] = graph.own_value(node, key)
            if key in _PRINCIPLED_COLORS:
                params[key] = graph.own_color(node, key)
        elif key in _PRINCIPLED_COLORS:
            params[key] = graph.color(node, key)
        else:
            params[key] = graph.value(node, key)
    return params


def _linked_principled(graph, node, factor, params):
    """Principled with linked inputs: the core's principled_v1 operation computes the lobes'
    colours and weights per hit; lobes that constant inputs rule out are left out."""
    compiler, builder = graph.compiler, graph.compiler.builder
    linked = {key for key, _ in _PRINCIPLED_OP_INPUTS if graph.is_program_input(node, key)}
    inputs = [compiler.input(node, key, kind).slot for key, kind in _PRINCIPLED_OP_INPUTS]
    widths = (3, 1, 3, 1, 1, 3, 1, 1, 1)
    outputs = [builder.allocate([0.0] * w) for w in widths]
    compiler.emit("principled_v1", *inputs, *outputs)
    (diffuse_color, diffuse_weight, f0, specular_weight, glass_weight, glass_color, roughness, clearcoat,
     specular_ior) = outputs

    def may_be(key, predicate):
        return key in linked or predicate(params[key])

    metallic_below_one = may_be("Metallic", lambda v: v < 1.0)
    transmission_on = may_be("Transmission", lambda v: v > WEIGHT_CUTOFF)
    elements = []
    if metallic_below_one and may_be("Transmission", lambda v: v < 1.0):
        elements.append(principled_diffuse_element(Linked(diffuse_color, VECTOR), Linked(roughness, FLOAT),
                                                   graph.times(factor, Linked(diffuse_weight, FLOAT))))
        if may_be("Sheen", lambda v: v > WEIGHT_CUTOFF):
            sheen_inputs = [compiler.input(node, key, kind).slot for key, kind in _PRINCIPLED_SHEEN_INPUTS]
            sheen_color = builder.allocate([0.0] * 3)
            compiler.emit("principled_sheen", *sheen_inputs, sheen_color)
            elements.append(sheen_element(Linked(sheen_color, VECTOR), factor))
    if may_be("Specular", lambda v: v > 0.0) or may_be("Metallic", lambda v: v > 0.0):
        glossy = glossy_element(Linked(f0, VECTOR), Linked(roughness, FLOAT), "principled_v1",
                                graph.times(factor, Linked(specular_weight, FLOAT)),
                                principled_specular_ior(max(params["Specular"], 0.0)))
        if "Specular" in linked:
            glossy.setdefault("inputs", {})["ior"] = specular_ior
        elements.append(glossy)
    if transmission_on and metallic_below_one:
        # The glass' roughnesses stay constant (a linked Roughness warns in _principled).
        # Specular Tint on the glass' reflection: its constant (a linked one: its own value, warned).
        if "Specular Tint" in linked:
            graph.warn(f"node {graph.describe(node)}: a linked Specular Tint tints the glass' reflection by its own "
                       "value (per hit on the specular lobe only)")
        elements.append(principled_glass_element(Linked(glass_color, VECTOR), params["IOR"], params["Roughness"],
                                                 params["Transmission Roughness"],
                                                 graph.times(factor, Linked(glass_weight, FLOAT)),
                                                 _clamp01(params["Specular Tint"])))
    if may_be("Clearcoat", lambda v: v > WEIGHT_CUTOFF):
        elements.append(clearcoat_element(graph.value_input(node, "Clearcoat Roughness"), factor,
                                          Linked(clearcoat, FLOAT)))
    emission = graph.color_input(node, "Emission")
    strength = graph.times(factor, graph.value_input(node, "Emission Strength"))
    if strength.scale != 0.0 and (isinstance(emission, Linked) or max(emission) > 0.0):
        elements.append(emission_element(emission, strength))
    return elements


def _principled(graph, node, factor, depth):
    params = _principled_params(graph, node)
    for key in ("Base Color", "Subsurface Color"):
        if not isinstance(params[key], Linked):
            _warn_above_one(graph, node, key, params[key])
    unsupported = [
        (graph.is_program_input(node, "Subsurface") or params["Subsurface"] > WEIGHT_CUTOFF,
         "subsurface scattering is rendered as diffuse"),
        ((graph.is_program_input(node, "Transmission") or params["Transmission"] > WEIGHT_CUTOFF)
         and params["Metallic"] < 1.0 and graph.is_program_input(node, "Roughness"),
         "a per-hit Roughness on the transmission is not supported yet; the glass uses the input's own value"),
    ]
    for condition, text in unsupported:
        if condition:
            graph.warn(f"node {graph.describe(node)}: {text}")
    graph.normal_input(node, "Normal")
    # Alpha as Cycles' Principled v1 (svm_node_closure_bsdf): a Transparent BSDF of weight
    # 1 - alpha, every other closure (emission too) times alpha, alpha clamped to [0, 1].
    factor = _as_factor(factor)
    transparent = []
    if graph.is_program_input(node, "Alpha") or params["Alpha"] < 1.0:
        clear, opaque = graph.complement_factors(node, "Alpha")
        transparent = [transparent_element([1.0, 1.0, 1.0], graph.scaled(factor, clear))]
        factor = graph.scaled(factor, opaque)
    if any(graph.is_program_input(node, key) for key in _PRINCIPLED_LINKABLE):
        elements = _linked_principled(graph, node, factor, params)
    else:
        elements = principled_elements(params, factor)
    for element in elements:
        if element["type"] == "glossy":
            _principled_anisotropy(graph, node, element, params)
        elif element["type"] == "clearcoat":
            _clearcoat_normal(graph, node, element)
    return elements + transparent


def _principled_anisotropy(graph, node, element, params):
    """Anisotropic, Anisotropic Rotation and Tangent on the specular lobe (Cycles 3.4: alpha_x =
    r² / aspect, alpha_y = r² · aspect, aspect = sqrt(1 - 0.9 anisotropic), the tangent rotated
    about N by rotation · 2π; core/render/bsdf/anisotropic_glossy.h). An unlinked Tangent is
    Cycles' default: the radial tangent around the Generated coordinates' Z axis."""
    anisotropic = graph.value_input(node, "Anisotropic")
    if not isinstance(anisotropic, Linked) and not anisotropic > 0.0:
        return
    element["anisotropy"] = _clamp01(bind(element, "anisotropy", anisotropic))
    if "Anisotropic Rotation" in graph.nodes[node]["inputs"]:
        rotation = graph.value_input(node, "Anisotropic Rotation")
        element["rotation"] = bind(element, "rotation", rotation)
        if not element["rotation"]:
            del element["rotation"]
    tangent = None
    if graph.is_program_input(node, "Tangent"):
        tangent = graph.compiler.input(node, "Tangent", VECTOR)
    if not isinstance(tangent, Linked):
        tangent = radial_tangent(graph.compiler)
    element.setdefault("inputs", {})["tangent"] = tangent.slot


def _clearcoat_normal(graph, node, element):
    """Cycles' clearcoat normal: the Clearcoat Normal input when linked, else the interpolated
    shading normal (sd->N) even where the Normal input bends the other lobes."""
    normal = None
    if graph.is_program_input(node, "Clearcoat Normal"):
        normal = graph.compiler.input(node, "Clearcoat Normal", VECTOR)
    elif graph.is_program_input(node, "Normal"):
        normal = geometry_output(graph.compiler, "NORMAL")
    if isinstance(normal, Linked):
        element.setdefault("inputs", {})["normal"] = normal.slot


MATERIAL_CONVERTERS = with_morpho_nodes(with_mix_and_add({
    "BSDF_PRINCIPLED": _principled,
    "BSDF_DIFFUSE": _diffuse,
    "BSDF_GLOSSY": _glossy,
    "BSDF_ANISOTROPIC": _glossy,
    "BSDF_GLASS": _glass,
    "EMISSION": _emission,
    "BSDF_TRANSPARENT": _transparent,
    "BSDF_TRANSLUCENT": _translucent,
}))


def material_from_graph(name, graph):
    """A material's node graph -> (material dict, warnings)."""
    reader = ShaderGraph(graph, f"Material '{name}'")
    elements = reader.shader_elements(reader.surface_link(), 1.0, MATERIAL_CONVERTERS)
    desc = {"name": name, "elements": elements}
    bound = any("inputs" in e for e in elements) or reader.normal_slot is not None
    if bound:
        desc["program"] = reader.program()
        if reader.normal_slot is not None:
            desc["normal"] = reader.normal_slot
    return desc, reader.warnings.messages


def material_from_viewport_color(name, diffuse_color):
    """A material without nodes renders as Lambertian with its Viewport Display colour, as in
    Cycles."""
    return {"name": name, "elements": [diffuse_element([float(c) for c in diffuse_color[:3]], 1.0)]}
