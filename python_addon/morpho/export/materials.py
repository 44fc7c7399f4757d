"""Blender materials (as plain node graphs) -> Morpho material dicts (lists of elements).

A Morpho material is the sum of its elements (Dong et al. 2006, section 3). Supported nodes:
Principled BSDF, Diffuse, Glossy, Anisotropic (as Glossy), Glass, Emission, Mix Shader and Add
Shader, with constant inputs (or RGB / Value nodes linked to them), plus Morpho's own nodes
(export/morpho_nodes.py: Thin Film, Spectral Conductor, Morpho Material, and a Spectrum on a
BSDF's Color, which makes that element spectral). The Principled mapping
follows Cycles' Principled v1 (intern/cycles/kernel/svm/closure.h) and is documented with its
derivation in docs/BLENDER.md.

Each element carries a `weight` (the Mix Shader factors and Principled's lobe weights); for
diffuse it is the contract's `weight`, for the others an optional multiplier applied after the
Fresnel term, omitted when it is 1.
"""

from .morpho_nodes import linked_spectrum, with_morpho_nodes
from .shader_graph import LUMINANCE_REC709, ShaderGraph, with_mix_and_add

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


def _weighted(element, weight):
    if weight != 1.0:
        element["weight"] = weight
    return element


def diffuse_element(color, weight):
    return {"type": "diffuse", "color": _reflectance(color), "weight": weight}


def glossy_element(color, roughness, fresnel, weight, ior=1.5):
    element = {"type": "glossy", "color": _reflectance(color), "roughness": _clamp01(roughness),
               "fresnel": fresnel}
    if fresnel == "dielectric":
        element["ior"] = ior
    return _weighted(element, weight)


def mirror_element(color, weight):
    return _weighted({"type": "mirror", "color": _reflectance(color)}, weight)


def glass_element(color, ior, weight):
    return _weighted({"type": "glass", "color": _reflectance(color), "ior": max(ior, 1e-5)}, weight)


def emission_element(color, strength):
    return {"type": "emission", "color": _non_negative(color), "strength": strength}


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


def _tint(graph, node):
    """(colour, spectrum or None) of a BSDF's Color input."""
    spectrum = linked_spectrum(graph, node, "Color")
    if spectrum:
        return [1.0, 1.0, 1.0], spectrum
    color = graph.color(node, "Color")
    _warn_above_one(graph, node, "Color", color)
    return color, None


def _warn_normal(graph, node, input_id="Normal"):
    graph.warn_if_linked(node, input_id, "bump and normal maps are not supported yet and are ignored")


def _diffuse(graph, node, factor, depth):
    if graph.value(node, "Roughness") > 0.0:
        graph.warn(f"node {graph.describe(node)}: Oren-Nayar roughness is not supported yet; "
                   "rendered as Lambertian")
    _warn_normal(graph, node)
    color, spectrum = _tint(graph, node)
    return [_spectral(diffuse_element(color, factor), spectrum)]


def _glossy(graph, node, factor, depth):
    _warn_normal(graph, node)
    color, spectrum = _tint(graph, node)
    if graph.prop(node, "distribution") == "SHARP":
        return [_spectral(mirror_element(color, factor), spectrum)]
    if graph.node_type(node) == "BSDF_ANISOTROPIC" and graph.value(node, "Anisotropy") != 0.0:
        graph.warn(f"node {graph.describe(node)}: anisotropy is not supported yet; rendered isotropic")
    return [_spectral(glossy_element(color, graph.value(node, "Roughness"), "none", factor), spectrum)]


def _glass(graph, node, factor, depth):
    _warn_normal(graph, node)
    if graph.prop(node, "distribution") != "SHARP" and graph.value(node, "Roughness") > 0.0:
        graph.warn(f"node {graph.describe(node)}: rough glass is not supported yet; rendered smooth")
    color, spectrum = _tint(graph, node)
    return [_spectral(glass_element(color, graph.value(node, "IOR"), factor), spectrum)]


def _emission(graph, node, factor, depth):
    strength = graph.value(node, "Strength") * factor
    if strength == 0.0:
        return []
    color, spectrum = _tint(graph, node)
    return [_spectral(emission_element(color, strength), spectrum)]


def principled_specular_f0(base_color, metallic, specular, specular_tint):
    """F0 of Principled v1's one specular lobe (Cycles' cspec0):
    lerp(0.08 * specular * tint_colour, base_color, metallic), the tint colour being
    lerp(1, base_color / luminance(base_color), specular_tint).

    Schlick's F(θ) = F0 + (1 - F0)(1 - cosθ)^5 is affine in F0, so this one lobe equals the sum of
    a dielectric lobe (F0 = 0.08 · specular, weight 1 - metallic) and a metallic lobe
    (F0 = base colour, weight metallic) exactly.
    """
    luminance = sum(w * c for w, c in zip(LUMINANCE_REC709, base_color))
    hue = [c / luminance for c in base_color] if luminance > 0.0 else [1.0, 1.0, 1.0]
    tint = _lerp([1.0, 1.0, 1.0], hue, specular_tint)
    dielectric = [0.08 * specular * t for t in tint]
    return _lerp(dielectric, base_color, metallic)


def principled_elements(params, factor=1.0):
    """Principled BSDF v1 parameters (a dict keyed by Blender's input names) -> elements.

    diffuse weight (1 - metallic)(1 - transmission), colour lerp(base, subsurface colour,
    subsurface); one Schlick glossy lobe with F0 = principled_specular_f0(...), weight
    1 - transmission·(1 - metallic); glass with the base colour, weight
    transmission·(1 - metallic); clearcoat as a Schlick lobe with F0 = 0.04 (IOR 1.5), weight
    0.25·clearcoat, roughness "Clearcoat Roughness"; emission colour × strength.
    """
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
        elements.append(diffuse_element(color, factor * diffuse_weight))
    specular = max(params["Specular"], 0.0)
    if specular_weight > WEIGHT_CUTOFF and specular + metallic > WEIGHT_CUTOFF:
        f0 = principled_specular_f0(base, metallic, specular, _clamp01(params["Specular Tint"]))
        elements.append(glossy_element(f0, roughness, "schlick", factor * specular_weight))
    if glass_weight > WEIGHT_CUTOFF:
        elements.append(glass_element(base, params["IOR"], factor * glass_weight))
    clearcoat = max(params["Clearcoat"], 0.0)
    if clearcoat > WEIGHT_CUTOFF:
        elements.append(glossy_element([0.04] * 3, params["Clearcoat Roughness"], "schlick",
                                       factor * 0.25 * clearcoat))
    strength = params["Emission Strength"] * factor
    if strength != 0.0 and max(params["Emission"]) > 0.0:
        elements.append(emission_element(params["Emission"], strength))
    return elements


_PRINCIPLED_COLORS = ("Base Color", "Subsurface Color", "Emission")
_PRINCIPLED_VALUES = ("Subsurface", "Metallic", "Specular", "Specular Tint", "Roughness",
                      "Anisotropic", "Sheen", "Clearcoat", "Clearcoat Roughness", "IOR",
                      "Transmission", "Transmission Roughness", "Emission Strength", "Alpha")


def _principled(graph, node, factor, depth):
    params = {key: graph.color(node, key) for key in _PRINCIPLED_COLORS}
    params.update({key: graph.value(node, key) for key in _PRINCIPLED_VALUES})
    for key in ("Base Color", "Subsurface Color"):
        _warn_above_one(graph, node, key, params[key])
    unsupported = [
        (params["Subsurface"] > WEIGHT_CUTOFF, "subsurface scattering is rendered as diffuse"),
        (params["Sheen"] > WEIGHT_CUTOFF, "sheen is not supported yet and is ignored"),
        (params["Anisotropic"] != 0.0, "anisotropy is not supported yet; rendered isotropic"),
        (params["Alpha"] < 1.0, "alpha (transparency) is not supported yet; rendered opaque"),
        (params["Transmission"] > WEIGHT_CUTOFF and params["Metallic"] < 1.0
         and (params["Roughness"] > 0.0 or params["Transmission Roughness"] > 0.0),
         "rough transmission is not supported yet; rendered as smooth glass"),
    ]
    for condition, text in unsupported:
        if condition:
            graph.warn(f"node {graph.describe(node)}: {text}")
    for input_id in ("Normal", "Clearcoat Normal", "Tangent"):
        _warn_normal(graph, node, input_id)
    return principled_elements(params, factor)


MATERIAL_CONVERTERS = with_morpho_nodes(with_mix_and_add({
    "BSDF_PRINCIPLED": _principled,
    "BSDF_DIFFUSE": _diffuse,
    "BSDF_GLOSSY": _glossy,
    "BSDF_ANISOTROPIC": _glossy,
    "BSDF_GLASS": _glass,
    "EMISSION": _emission,
}))


def material_from_graph(name, graph):
    """A material's node graph -> (material dict, warnings)."""
    reader = ShaderGraph(graph, f"Material '{name}'")
    elements = reader.shader_elements(reader.surface_link(), 1.0, MATERIAL_CONVERTERS)
    return {"name": name, "elements": elements}, reader.warnings.messages


def material_from_viewport_color(name, diffuse_color):
    """A material without nodes renders as Lambertian with its Viewport Display colour, as in
    Cycles."""
    return {"name": name, "elements": [diffuse_element([float(c) for c in diffuse_color[:3]], 1.0)]}
