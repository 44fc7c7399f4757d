"""Shader graphs (plain data, as export/blender_nodes.py reads them) -> Morpho element lists."""
import math
import pathlib
import sys

import numpy as np
import pytest

import morpho_core

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[2] / "python_addon"))
from morpho.export import materials  # noqa: E402
from morpho.export.materials import material_from_graph, principled_specular_f0  # noqa: E402

PRINCIPLED_DEFAULTS = {
    "Base Color": (0.8, 0.8, 0.8, 1.0), "Subsurface": 0.0, "Subsurface Color": (0.8, 0.8, 0.8, 1.0),
    "Metallic": 0.0, "Specular": 0.5, "Specular Tint": 0.0, "Roughness": 0.5, "Anisotropic": 0.0,
    "Sheen": 0.0, "Sheen Tint": 0.5, "Clearcoat": 0.0, "Clearcoat Roughness": 0.03, "IOR": 1.45, "Transmission": 0.0,
    "Transmission Roughness": 0.0, "Emission": (0.0, 0.0, 0.0, 1.0), "Emission Strength": 1.0,
    "Alpha": 1.0, "Normal": (0.0, 0.0, 0.0), "Clearcoat Normal": (0.0, 0.0, 0.0),
    "Tangent": (0.0, 0.0, 0.0),
}
DEFAULTS = {
    "BSDF_PRINCIPLED": PRINCIPLED_DEFAULTS,
    "BSDF_DIFFUSE": {"Color": (0.8, 0.8, 0.8, 1.0), "Roughness": 0.0, "Normal": (0, 0, 0)},
    "BSDF_GLOSSY": {"Color": (0.8, 0.8, 0.8, 1.0), "Roughness": 0.5, "Normal": (0, 0, 0)},
    "BSDF_GLASS": {"Color": (1.0, 1.0, 1.0, 1.0), "Roughness": 0.0, "IOR": 1.45, "Normal": (0, 0, 0)},
    "EMISSION": {"Color": (1.0, 1.0, 1.0, 1.0), "Strength": 1.0},
    "BSDF_TRANSLUCENT": {"Color": (0.8, 0.8, 0.8, 1.0), "Normal": (0, 0, 0)},
    "MIX_SHADER": {"Fac": 0.5, "Shader": None, "Shader_001": None},
    "ADD_SHADER": {"Shader": None, "Shader_001": None},
    "OUTPUT_MATERIAL": {"Surface": None},
    "RGB": {}, "VALUE": {}, "TEX_IMAGE": {"Vector": (0, 0, 0)}, "BSDF_VELVET": {"Color": (1, 1, 1, 1)},
    "TEX_MAGIC": {"Vector": (0, 0, 0)},
}
OUTPUTS = {"RGB": {"Color": (0.2, 0.4, 0.6, 1.0)}, "VALUE": {"Value": 0.25},
           "TEX_IMAGE": {"Color": None, "Alpha": None}, "TEX_MAGIC": {"Color": None}}


def make_node(node_type, inputs=None, properties=None):
    """A node of the plain graph; inputs: identifier -> constant, or ("link", node, socket)."""
    sockets = {identifier: {"name": identifier.replace("_001", ""), "value": default}
               for identifier, default in DEFAULTS[node_type].items()}
    for identifier, value in (inputs or {}).items():
        if isinstance(value, tuple) and value and value[0] == "link":
            sockets[identifier]["link"] = {"node": value[1], "socket": value[2]}
        else:
            sockets[identifier]["value"] = value
    return {"type": node_type, "kind": node_type.title(), "inputs": sockets,
            "outputs": dict(OUTPUTS.get(node_type, {})), "properties": properties or {}}


def graph_with(surface_node, **nodes):
    """Output -> `surface_node` (a name in nodes)."""
    link = ("link", surface_node, "BSDF")
    nodes["Material Output"] = make_node("OUTPUT_MATERIAL", {"Surface": link})
    return {"output": "Material Output", "nodes": nodes}


def elements_of(graph):
    desc, warnings = material_from_graph("Test", graph)
    return desc["elements"], warnings


def dielectric_fresnel(cos_theta, ior):
    """Exact unpolarised Fresnel reflectance of a dielectric (Born & Wolf), cos_theta outside."""
    sin_t = math.sqrt(max(0.0, 1.0 - cos_theta ** 2)) / ior
    if sin_t >= 1.0:
        return 1.0
    cos_t = math.sqrt(1.0 - sin_t ** 2)
    rs = (cos_theta - ior * cos_t) / (cos_theta + ior * cos_t)
    rp = (ior * cos_theta - cos_t) / (ior * cos_theta + cos_t)
    return 0.5 * (rs * rs + rp * rp)


def principled_fresnel(cspec0, ior, cos_theta):
    """Cycles 3.4's interpolate_fresnel_color: cspec0 blended to white by the renormalised
    dielectric Fresnel."""
    f0 = dielectric_fresnel(1.0, ior)
    fh = (dielectric_fresnel(cos_theta, ior) - f0) / (1.0 - f0)
    return cspec0 * (1.0 - fh) + fh


def test_default_principled_is_diffuse_plus_dielectric_specular():
    elements, warnings = elements_of(graph_with("P", P=make_node("BSDF_PRINCIPLED")))
    assert warnings == []
    diffuse, glossy = elements
    # Burley's diffuse (Cycles 3.4's principled diffuse) with the Principled roughness.
    assert diffuse == {"type": "principled_diffuse", "color": pytest.approx([0.8] * 3), "weight": 1.0,
                       "roughness": pytest.approx(0.5)}
    assert glossy["type"] == "glossy" and glossy["fresnel"] == "principled_v1"
    assert glossy["color"] == pytest.approx([0.04] * 3)  # cspec0 = 0.08 * specular(0.5)
    assert glossy["ior"] == pytest.approx(1.5)  # 2 / (1 - sqrt(0.08 * 0.5)) - 1
    assert glossy["roughness"] == pytest.approx(0.5)
    assert "weight" not in glossy


def test_metallic_principled_has_no_diffuse_and_base_colour_f0():
    node = make_node("BSDF_PRINCIPLED",
                     {"Base Color": (0.9, 0.6, 0.2, 1.0), "Metallic": 1.0, "Roughness": 0.2})
    elements, _ = elements_of(graph_with("P", P=node))
    assert [e["type"] for e in elements] == ["glossy"]
    assert elements[0]["color"] == pytest.approx([0.9, 0.6, 0.2])


@pytest.mark.parametrize("metallic", [0.0, 0.3, 0.7, 1.0])
@pytest.mark.parametrize("specular_tint", [0.0, 0.6])
def test_one_specular_lobe_equals_dielectric_plus_metallic_lobes(metallic, specular_tint):
    """Cycles' cspec0 with its tint luminance 0.3 r + 0.6 g + 0.1 b; the principled Fresnel is
    affine in cspec0, so one lobe is the dielectric and metallic lobes' sum."""
    base = np.array([0.7, 0.3, 0.1])
    f0 = np.array(principled_specular_f0(list(base), metallic, 0.5, specular_tint))
    luminance = 0.3 * base[0] + 0.6 * base[1] + 0.1 * base[2]
    tint = (1 - specular_tint) + specular_tint * base / luminance
    for cos_theta in np.linspace(0.01, 1.0, 9):
        two_lobes = ((1 - metallic) * principled_fresnel(0.04 * tint, 1.5, cos_theta)
                     + metallic * principled_fresnel(base, 1.5, cos_theta))
        assert principled_fresnel(f0, 1.5, cos_theta) == pytest.approx(two_lobes, rel=1e-9)
    # Head-on it is cspec0, at grazing white, between them not Schlick's curve.
    assert principled_fresnel(f0, 1.5, 1.0) == pytest.approx(f0)
    assert principled_fresnel(f0, 1.5, 1e-6) == pytest.approx(np.ones(3), abs=1e-4)


def test_transmission_splits_into_glass_and_weighted_specular():
    node = make_node("BSDF_PRINCIPLED", {"Transmission": 0.75, "Metallic": 0.2, "IOR": 1.5,
                                         "Roughness": 0.0, "Base Color": (1.0, 0.9, 0.8, 1.0)})
    elements, warnings = elements_of(graph_with("P", P=node))
    by_type = {e["type"]: e for e in elements}
    glass_weight = 0.75 * (1 - 0.2)
    assert by_type["principled_diffuse"]["weight"] == pytest.approx((1 - 0.2) * (1 - 0.75))
    assert by_type["glass"]["weight"] == pytest.approx(glass_weight)
    assert by_type["glass"]["ior"] == pytest.approx(1.5)
    assert by_type["glass"]["color"] == pytest.approx([1.0, 0.9, 0.8])
    assert by_type["glossy"]["weight"] == pytest.approx(1 - glass_weight)
    assert warnings == []


def test_rough_transmission_has_cycles_refraction_roughness():
    """Cycles 3.4: reflection at Roughness, refraction at 1 - (1 - Roughness)(1 - Transmission
    Roughness); no warning any more."""
    node = make_node("BSDF_PRINCIPLED", {"Transmission": 1.0, "Roughness": 0.3, "Transmission Roughness": 0.5})
    elements, warnings = elements_of(graph_with("P", P=node))
    assert warnings == []
    glass = next(e for e in elements if e["type"] == "glass")
    assert glass["roughness"] == pytest.approx(0.3)
    assert glass["refraction_roughness"] == pytest.approx(1 - 0.7 * 0.5)
    smooth = make_node("BSDF_PRINCIPLED", {"Transmission": 1.0, "Roughness": 0.0})
    glass = next(e for e in elements_of(graph_with("P", P=smooth))[0] if e["type"] == "glass")
    assert "roughness" not in glass and "refraction_roughness" not in glass


def test_specular_tint_reaches_the_principled_glass_reflection():
    """Cycles 3.4 tints the glass' reflection (cspec0 = lerp(1, base, Specular Tint)); the core
    takes the glass element's "specular_tint" (core/render/bsdf/fresnel_tint.h)."""
    for roughness in (0.0, 0.3):
        node = make_node("BSDF_PRINCIPLED", {"Transmission": 1.0, "Roughness": roughness, "Specular Tint": 0.7,
                                             "Base Color": (0.9, 0.2, 0.1, 1.0)})
        elements, warnings = elements_of(graph_with("P", P=node))
        glass = next(e for e in elements if e["type"] == "glass")
        assert glass["specular_tint"] == pytest.approx(0.7) and warnings == []
        morpho_core.Scene().add_material({"name": "G", "elements": elements})  # the core takes it
    plain = make_node("BSDF_PRINCIPLED", {"Transmission": 1.0})
    assert "specular_tint" not in next(e for e in elements_of(graph_with("P", P=plain))[0] if e["type"] == "glass")


def test_clearcoat_and_emission():
    node = make_node("BSDF_PRINCIPLED", {"Clearcoat": 0.8, "Clearcoat Roughness": 0.1,
                                         "Emission": (1.0, 0.5, 0.0, 1.0), "Emission Strength": 3.0})
    elements, _ = elements_of(graph_with("P", P=node))
    coat = next(e for e in elements if e["type"] == "clearcoat")   # Cycles 3.4's GTR1 coat
    # The closure weight (1: its Glossy Color, as Cycles files it) and the coat 0.25 x Clearcoat.
    assert coat.get("weight", 1.0) == 1.0 and coat["clearcoat"] == pytest.approx(0.2) and "color" not in coat
    assert coat["roughness"] == pytest.approx(0.1)
    emission = [e for e in elements if e["type"] == "emission"][0]
    assert emission["color"] == pytest.approx([1.0, 0.5, 0.0]) and emission["strength"] == 3.0


def test_subsurface_mixes_its_colour_into_the_diffuse_and_warns():
    node = make_node("BSDF_PRINCIPLED", {"Subsurface": 0.5, "Base Color": (1.0, 0.0, 0.0, 1.0),
                                         "Subsurface Color": (0.0, 0.0, 1.0, 1.0)})
    elements, warnings = elements_of(graph_with("P", P=node))
    assert elements[0]["color"] == pytest.approx([0.5, 0.0, 0.5])
    assert any("subsurface" in w for w in warnings)


def test_basic_bsdf_nodes():
    cases = {
        "D": (make_node("BSDF_DIFFUSE", {"Color": (0.1, 0.2, 0.3, 1.0)}),
              {"type": "diffuse", "color": [0.1, 0.2, 0.3], "weight": 1.0}),
        "G": (make_node("BSDF_GLOSSY", {"Color": (0.5, 0.5, 0.5, 1.0), "Roughness": 0.25}),
              {"type": "glossy", "color": [0.5] * 3, "roughness": 0.25, "fresnel": "none"}),
        "M": (make_node("BSDF_GLOSSY", {"Color": (0.9, 0.9, 0.9, 1.0)}, {"distribution": "SHARP"}),
              {"type": "mirror", "color": [0.9] * 3}),
        "L": (make_node("BSDF_GLASS", {"IOR": 1.33}),
              {"type": "glass", "color": [1.0] * 3, "ior": 1.33}),
        "E": (make_node("EMISSION", {"Strength": 5.0}),
              {"type": "emission", "color": [1.0] * 3, "strength": 5.0}),
        "T": (make_node("BSDF_TRANSLUCENT", {"Color": (0.3, 0.6, 0.2, 1.0)}),
              {"type": "translucent", "color": [0.3, 0.6, 0.2]}),
    }
    for name, (node, expected) in cases.items():
        elements, warnings = elements_of(graph_with(name, **{name: node}))
        assert warnings == []
        assert len(elements) == 1
        for key, value in expected.items():
            assert elements[0][key] == pytest.approx(value), (name, key)


def test_principled_sheen_is_cycles_sheen_closure():
    """Cycles 3.4 (svm_closure.h): sheen weight = sheen · (1 - metallic)(1 - transmission) ·
    lerp(1, base / luminance(base), sheen tint); no warning any more."""
    base = (0.6, 0.3, 0.1)
    node = make_node("BSDF_PRINCIPLED", {"Base Color": (*base, 1.0), "Sheen": 0.8, "Sheen Tint": 1.0,
                                         "Metallic": 0.25, "Roughness": 0.7})
    elements, warnings = elements_of(graph_with("P", P=node))
    assert warnings == []
    by_type = {e["type"]: e for e in elements}
    luminance = 0.2126 * base[0] + 0.7152 * base[1] + 0.0722 * base[2]
    assert by_type["sheen"]["color"] == pytest.approx([0.8 * 0.75 * c / luminance for c in base])
    assert by_type["principled_diffuse"]["roughness"] == pytest.approx(0.7)
    untinted = make_node("BSDF_PRINCIPLED", {"Sheen": 0.5, "Sheen Tint": 0.0})
    elements, _ = elements_of(graph_with("P", P=untinted))
    assert next(e for e in elements if e["type"] == "sheen")["color"] == pytest.approx([0.5] * 3)
    assert "sheen" not in [e["type"] for e in elements_of(graph_with("P", P=make_node("BSDF_PRINCIPLED")))[0]]


def test_mix_and_add_shaders_scale_the_elements():
    graph = graph_with(
        "Add",
        Add=make_node("ADD_SHADER", {"Shader": ("link", "Mix", "Shader"),
                                     "Shader_001": ("link", "E", "Emission")}),
        Mix=make_node("MIX_SHADER", {"Fac": 0.25, "Shader": ("link", "D", "BSDF"),
                                     "Shader_001": ("link", "G", "BSDF")}),
        D=make_node("BSDF_DIFFUSE"),
        G=make_node("BSDF_GLOSSY"),
        E=make_node("EMISSION", {"Strength": 2.0}),
    )
    elements, _ = elements_of(graph)
    diffuse, glossy, emission = elements
    assert diffuse["weight"] == pytest.approx(0.75)
    assert glossy["weight"] == pytest.approx(0.25)
    assert emission["strength"] == pytest.approx(2.0)


def test_mix_factor_is_clamped_and_drops_the_empty_side():
    mix = make_node("MIX_SHADER", {"Fac": 1.7, "Shader": ("link", "D", "BSDF"),
                                   "Shader_001": ("link", "G", "BSDF")})
    graph = graph_with("Mix", Mix=mix,
                       D=make_node("BSDF_DIFFUSE"), G=make_node("BSDF_GLOSSY"))
    elements, _ = elements_of(graph)
    assert [e["type"] for e in elements] == ["glossy"]


def test_constant_nodes_linked_to_inputs_are_read():
    graph = graph_with("D", D=make_node("BSDF_DIFFUSE", {"Color": ("link", "RGB", "Color")}),
                       RGB=make_node("RGB"))
    elements, warnings = elements_of(graph)
    assert warnings == []
    assert elements[0]["color"] == pytest.approx([0.2, 0.4, 0.6])
    graph = graph_with("G", G=make_node("BSDF_GLOSSY", {"Roughness": ("link", "V", "Value")}),
                       V=make_node("VALUE"))
    assert elements_of(graph)[0][0]["roughness"] == pytest.approx(0.25)


def test_unsupported_texture_input_falls_back_to_own_value_with_one_warning():
    graph = graph_with(
        "Mix",
        Mix=make_node("MIX_SHADER", {"Shader": ("link", "P", "BSDF"),
                                     "Shader_001": ("link", "P", "BSDF")}),
        P=make_node("BSDF_PRINCIPLED", {"Base Color": ("link", "Tex", "Color")}),
        Tex=make_node("TEX_MAGIC"),
    )
    elements, warnings = elements_of(graph)
    assert len(warnings) == 1  # P is reached twice, its linked input warns once
    assert "'Base Color'" in warnings[0] and "'Tex'" in warnings[0] and "Material 'Test'" in warnings[0]
    assert elements[0]["color"] == pytest.approx([0.8] * 3)


def test_unsupported_shader_and_missing_output_render_black_with_a_warning():
    elements, warnings = elements_of(graph_with("V", V=make_node("BSDF_VELVET")))
    assert elements == [] and "not supported" in warnings[0]
    elements, warnings = elements_of({"output": None, "nodes": {}})
    assert elements == [] and "no active output" in warnings[0]
    output = make_node("OUTPUT_MATERIAL")
    empty = {"output": "Material Output", "nodes": {"Material Output": output}}
    elements, warnings = elements_of(empty)
    assert elements == [] and "nothing is connected" in warnings[0]


def test_non_finite_inputs_become_zero_with_a_warning():
    node = make_node("BSDF_DIFFUSE", {"Color": (float("nan"), 0.5, float("inf"), 1.0)})
    elements, warnings = elements_of(graph_with("D", D=node))
    assert elements[0]["color"] == [0.0, 0.5, 0.0]
    assert "not a finite number" in warnings[0]


def test_reflectances_are_clamped_to_0_1_with_a_warning_above_1():
    # The core rejects a reflectance above 1 (RGB or spectral): Blender's colours are clamped.
    node = make_node("BSDF_DIFFUSE", {"Color": (-1.0, 0.5, 2.0, 1.0)})
    elements, warnings = elements_of(graph_with("D", D=node))
    assert elements[0]["color"] == [0.0, 0.5, 1.0]
    assert any("above 1" in w and "Color" in w for w in warnings), warnings


def test_cyclic_graph_terminates_with_a_warning():
    add = make_node("ADD_SHADER", {"Shader": ("link", "A", "Shader"),
                                   "Shader_001": ("link", "D", "BSDF")})
    graph = graph_with("A", A=add,
                       D=make_node("BSDF_DIFFUSE"))
    elements, warnings = elements_of(graph)
    assert any("nested too deeply" in w for w in warnings)
    assert all(e["type"] == "diffuse" for e in elements)


def test_material_without_nodes_uses_the_viewport_colour():
    desc = materials.material_from_viewport_color("Plain", (0.1, 0.2, 0.3, 1.0))
    assert desc == {"name": "Plain", "elements": [
        {"type": "diffuse", "color": pytest.approx([0.1, 0.2, 0.3]), "weight": 1.0}]}
