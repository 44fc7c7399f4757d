"""The shader-node compiler (export/shader_compiler.py, node_ops.py) on plain graphs, without
Blender, checked against the core that loads and runs its programs (morpho_core): shared slots,
dead nodes, constant folding, cycles, shader-to-colour links, bump and texture offsets, the
Principled operation against the add-on's own formulas, worlds."""
import pathlib
import sys

import numpy as np
import pytest

import morpho_core

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[2] / "python_addon"))
from morpho.export import materials, node_ops, world  # noqa: E402
from morpho.export.shader_compiler import NodeCompiler  # noqa: E402

VALUE, VECTOR, RGBA, SHADER = "VALUE", "VECTOR", "RGBA", "SHADER"


def node(node_type, inputs=None, outputs=None, properties=None, values=None):
    """A plain graph node. inputs: identifier -> (type, value or ("link", node, socket))."""
    sockets = {}
    for identifier, (kind, value) in (inputs or {}).items():
        entry = {"name": identifier, "type": kind}
        if isinstance(value, tuple) and value and value[0] == "link":
            entry["link"] = {"node": value[1], "socket": value[2]}
            entry["value"] = None if kind == SHADER else (0.0 if kind == VALUE else (0.0, 0.0, 0.0))
        else:
            entry["value"] = value
        sockets[identifier] = entry
    outputs = outputs or {}
    return {"type": node_type, "kind": node_type.title(), "inputs": sockets,
            "outputs": dict(values or {}), "output_types": dict(outputs), "properties": properties or {}}


def link(name, socket):
    return ("link", name, socket)


def emission_graph(color_link, **nodes):
    nodes["Emission"] = node("EMISSION", {"Color": (RGBA, color_link), "Strength": (VALUE, 1.0)},
                             {"Emission": SHADER})
    nodes["Material Output"] = node("OUTPUT_MATERIAL", {"Surface": (SHADER, link("Emission", "Emission"))})
    return {"output": "Material Output", "nodes": nodes}


def noise(vector=(0.0, 0.0, 0.0)):
    return node("TEX_NOISE", {"Vector": (VECTOR, vector), "W": (VALUE, 0.0), "Scale": (VALUE, 5.0),
                              "Detail": (VALUE, 2.0), "Roughness": (VALUE, 0.5), "Distortion": (VALUE, 0.0)},
                {"Fac": VALUE, "Color": RGBA}, {"noise_dimensions": "3D"})


def math(operation, a, b=0.0):
    return node("MATH", {"Value": (VALUE, a), "Value_001": (VALUE, b), "Value_002": (VALUE, 0.0)},
                {"Value": VALUE}, {"operation": operation, "use_clamp": False})


def material(graph):
    desc, warnings = materials.material_from_graph("Test", graph)
    return desc, warnings


def image_diffuse_material(name, pixels, colorspace="sRGB"):
    """A Diffuse BSDF coloured by an Image Texture of packed `pixels` (closest texel, flat UV
    (0, 0, 0) lookup): (material desc, compiler warnings)."""
    image = node("TEX_IMAGE", {"Vector": (VECTOR, (0, 0, 0))}, {"Color": RGBA, "Alpha": VALUE},
                 {"image": {"name": name, "pixels": pixels, "colorspace": colorspace, "alpha": "STRAIGHT"},
                  "interpolation": "Closest", "extension": "REPEAT", "projection": "FLAT"})
    diffuse = node("BSDF_DIFFUSE", {"Color": (RGBA, link("Image", "Color")), "Roughness": (VALUE, 0.0),
                                    "Normal": (VECTOR, (0.0, 0.0, 0.0))}, {"BSDF": SHADER})
    output = node("OUTPUT_MATERIAL", {"Surface": (SHADER, link("Diffuse", "BSDF"))})
    return materials.material_from_graph(name, {"output": "Material Output", "nodes": {
        "Image": image, "Diffuse": diffuse, "Material Output": output}})


def ops_of(program):
    """Operation names of a program's instructions, in order."""
    names, code, out, pc = program["ops"], list(program["code"]), [], 0
    while pc < len(code):
        out.append(names[code[pc]])
        pc += 2 + code[pc + 1]
    return out


def run(program, slot, width=3, points=((0.1, 0.2, 0.3),)):
    p = np.asarray(points, np.float32)
    n = np.tile(np.float32([[0, 0, 1]]), (len(p), 1))
    return morpho_core.run_shader_program(program, [(slot, width)], p, n, n)


def test_modes_and_signatures_agree_with_the_core():
    core = {op["name"]: op for op in morpho_core.shader_ops()}
    for name, modes in node_ops.OP_MODES.items():
        assert name in core, name
        assert tuple(core[name]["modes"]) == modes, name


def test_every_node_compiles_into_a_program_the_core_accepts():
    """One graph with every node type the compiler knows, each feeding an emission colour."""
    for node_type, compile_node in node_ops.NODE_COMPILERS.items():
        if node_type in ("VALUE", "RGB", "CONSTANT"):
            continue
        probe = node(node_type, outputs={"Color": RGBA, "Value": VALUE, "Vector": VECTOR, "Fac": VALUE,
                                         "Result": VALUE, "Normal": VECTOR, "UV": VECTOR, "Image": RGBA,
                                         "Val": VALUE, "Generated": VECTOR, "Position": VECTOR,
                                         "Distance": VALUE, "Result_Float": VALUE, "Fresnel": VALUE,
                                         "Red": VALUE, "X": VALUE, "R": VALUE, "H": VALUE})
        output = next(o for o in ("Color", "Image", "Vector", "Normal", "UV", "Generated", "Position", "Result",
                                  "Result_Float", "Value", "Val", "Fac", "Distance", "Fresnel", "Red", "X", "R", "H")
                      if o in probe["output_types"])
        graph = emission_graph(link("Probe", output), Probe=probe)
        desc, _ = material(graph)
        if "program" in desc:
            morpho_core.shader_program_info(desc["program"])  # raises on a bad program


def test_outputs_are_shared_by_every_consumer_and_dead_nodes_are_dropped():
    graph = emission_graph(link("Add", "Value"),
                           Noise=noise(),
                           Add=math("ADD", link("Noise", "Fac"), link("Noise", "Fac")),
                           Unused=math("SINE", link("Noise", "Fac")))
    desc, warnings = material(graph)
    assert warnings == []
    names = ops_of(desc["program"])
    assert names.count("noise_texture") == 1      # one instruction, its slot read twice
    assert names.count("math") == 1               # 'Unused' reaches nothing: never compiled
    code = list(desc["program"]["code"])
    add_at = names.index("math")
    pc = 0
    for _ in range(add_at):
        pc += 2 + code[pc + 1]
    args = code[pc + 2:pc + 2 + code[pc + 1]]
    assert args[2] == args[3]                      # both inputs: the same slot


def test_constant_nodes_fold_in_the_core_with_the_per_hit_code():
    graph = emission_graph(link("Mul", "Value"),
                           Value=node("VALUE", outputs={"Value": VALUE}, values={"Value": 0.3}),
                           Sqrt=math("SQRT", link("Value", "Value")),
                           Mul=math("MULTIPLY", link("Sqrt", "Value"), 2.0))
    desc, _ = material(graph)
    info = morpho_core.shader_program_info(desc["program"])
    assert info["instructions"] == 0 and info["folded"] >= 2
    slot = desc["elements"][0]["inputs"]["color"]
    assert all(info["constant_slots"][slot:slot + 3])
    assert run(desc["program"], slot)[0] == pytest.approx([2.0 * 0.3 ** 0.5] * 3, rel=1e-6)
    # The core applies the folded value to the element and keeps no program.
    scene = morpho_core.Scene()
    scene.add_material(desc)


def test_a_cycle_of_links_warns_naming_its_nodes_and_compiles():
    graph = emission_graph(link("A", "Value"), A=math("ADD", link("B", "Value"), 0.5),
                           B=math("MULTIPLY", link("A", "Value"), 2.0))
    desc, warnings = material(graph)
    assert any("cycle" in w and "'A'" in w and "'B'" in w for w in warnings), warnings
    morpho_core.shader_program_info(desc["program"])


def test_a_shader_linked_into_a_colour_warns_and_uses_the_own_value():
    graph = emission_graph(link("Diffuse", "BSDF"),
                           Diffuse=node("BSDF_DIFFUSE", {"Color": (RGBA, (0.5, 0.5, 0.5, 1.0))}, {"BSDF": SHADER}))
    graph["nodes"]["Emission"]["inputs"]["Color"]["value"] = (0.2, 0.3, 0.4, 1.0)
    desc, warnings = material(graph)
    assert any("shader" in w and "'Diffuse'" in w for w in warnings), warnings
    assert desc["elements"][0]["color"] == pytest.approx([0.2, 0.3, 0.4])


def test_bump_and_image_vectors_are_compiled_at_three_offsets():
    graph = emission_graph(link("Bump", "Normal"),
                           Noise=noise(),
                           Bump=node("BUMP", {"Strength": (VALUE, 1.0), "Distance": (VALUE, 0.1),
                                              "Height": (VALUE, link("Noise", "Fac")), "Normal": (VECTOR, (0, 0, 0))},
                                     {"Normal": VECTOR}, {"invert": False}))
    desc, _ = material(graph)
    names = ops_of(desc["program"])
    assert names.count("noise_texture") == 3 and names.count("set_offset") == 3
    assert names[-1] == "bump"
    image = node("TEX_IMAGE", {"Vector": (VECTOR, (0, 0, 0))}, {"Color": RGBA, "Alpha": VALUE},
                 {"image": {"name": "Leaf", "path": "/nonexistent/leaf.png", "colorspace": "sRGB",
                            "alpha": "STRAIGHT"}, "interpolation": "Linear", "extension": "REPEAT",
                  "projection": "FLAT"})
    desc, _ = material(emission_graph(link("Image", "Color"), Image=image))
    assert ops_of(desc["program"]).count("uv_map") == 3  # the implicit UV, at three offsets
    assert desc["program"]["images"][0]["name"] == "Leaf"
    assert "$uv" in desc["program"]["attributes"]


def instruction_args(program, op_name):
    """The argument lists of every instruction of `op_name`, in order."""
    names, code, out, pc = program["ops"], list(program["code"]), [], 0
    while pc < len(code):
        if names[code[pc]] == op_name:
            out.append(code[pc + 2:pc + 2 + code[pc + 1]])
        pc += 2 + code[pc + 1]
    return out


def test_one_uv_map_is_interpolated_once_per_offset_for_every_reader():
    def image(name, vector):
        return node("TEX_IMAGE", {"Vector": (VECTOR, vector)}, {"Color": RGBA, "Alpha": VALUE},
                    {"image": {"name": name, "path": f"/nonexistent/{name}.png", "colorspace": "sRGB",
                               "alpha": "STRAIGHT"}, "interpolation": "Linear", "extension": "REPEAT",
                     "projection": "FLAT"})

    def mix(a, b):
        return node("MIX_RGB", {"Fac": (VALUE, 0.5), "Color1": (RGBA, a), "Color2": (RGBA, b)}, {"Color": RGBA},
                    {"blend_type": "MIX", "use_clamp": False})

    # The default map read three ways (a UV Map node, Texture Coordinate's UV, an image's unlinked
    # Vector) and another map once.
    nodes = dict(Map=node("UVMAP", {}, {"UV": VECTOR}, {"uv_map": ""}),
                 Coords=node("TEX_COORD", {}, {"UV": VECTOR}),
                 Other=node("UVMAP", {}, {"UV": VECTOR}, {"uv_map": "Other"}),
                 A=image("A", link("Map", "UV")), B=image("B", link("Coords", "UV")), C=image("C", (0, 0, 0)),
                 D=image("D", link("Other", "UV")),
                 AB=mix(link("A", "Color"), link("B", "Color")), CD=mix(link("C", "Color"), link("D", "Color")),
                 All=mix(link("AB", "Color"), link("CD", "Color")))
    desc, warnings = material(emission_graph(link("All", "Color"), **nodes))
    assert warnings == []
    program = desc["program"]
    uv_maps = instruction_args(program, "uv_map")
    assert len(uv_maps) == 6  # two maps at three offsets each
    assert sorted(program["attributes"][a[0]] for a in uv_maps) == ["$uv"] * 3 + ["Other"] * 3
    vectors = [tuple(a[6:9]) for a in instruction_args(program, "image_texture")]
    assert len(vectors) == 4 and len(set(vectors[:3])) == 1 and vectors[3] != vectors[0]
    assert set(vectors[0]) | set(vectors[3]) == {a[1] for a in uv_maps}  # each offset's own slot
    morpho_core.run_shader_program(program, [(0, 3)], np.zeros((1, 3), np.float32), np.float32([[0, 0, 1]]),
                                   np.float32([[0, 0, 1]]))  # the core accepts it


def test_linked_mix_factor_gives_both_shaders_per_hit_weights():
    graph = {"output": "Material Output", "nodes": {
        "Noise": noise(),
        "A": node("BSDF_DIFFUSE", {"Color": (RGBA, (0.8, 0.1, 0.1, 1.0)), "Roughness": (VALUE, 0.0)}, {"BSDF": SHADER}),
        "B": node("BSDF_DIFFUSE", {"Color": (RGBA, (0.1, 0.1, 0.8, 1.0)), "Roughness": (VALUE, 0.0)}, {"BSDF": SHADER}),
        "Mix": node("MIX_SHADER", {"Fac": (VALUE, link("Noise", "Fac")), "Shader": (SHADER, link("A", "BSDF")),
                                   "Shader_001": (SHADER, link("B", "BSDF"))}, {"Shader": SHADER}),
        "Material Output": node("OUTPUT_MATERIAL", {"Surface": (SHADER, link("Mix", "Shader"))}),
    }}
    desc, warnings = material(graph)
    assert warnings == []
    first, second = desc["elements"]
    points = [(0.1, 0.2, 0.3), (1.7, -0.4, 0.9)]
    w1 = run(desc["program"], first["inputs"]["weight"], 1, points)[:, 0]
    w2 = run(desc["program"], second["inputs"]["weight"], 1, points)[:, 0]
    assert w1 + w2 == pytest.approx([1.0, 1.0])
    assert 0.0 < w1[0] < 1.0 and w1[0] != pytest.approx(w1[1])


def test_principled_operation_matches_the_constant_formulas():
    """principled_v1 and principled_sheen (core) and principled_elements (add-on) are one mapping
    in two places."""
    rng = np.random.default_rng(4)
    for _ in range(20):
        params = dict(materials_defaults())
        params.update({"Base Color": tuple(rng.uniform(0, 1, 3)) + (1.0,), "Metallic": rng.uniform(0, 1),
                       "Specular": rng.uniform(0, 1), "Specular Tint": rng.uniform(0, 1),
                       "Roughness": rng.uniform(0, 1), "Transmission": rng.uniform(0, 1),
                       "Subsurface": rng.uniform(0, 1), "Clearcoat": rng.uniform(0, 1),
                       "Sheen": rng.uniform(0, 1), "Sheen Tint": rng.uniform(0, 1)})
        constant = materials.principled_elements({k: (list(v[:3]) if isinstance(v, tuple) else v)
                                                  for k, v in params.items()})
        inputs = {k: (RGBA if isinstance(v, tuple) else VALUE, v) for k, v in params.items()}
        inputs["Metallic"] = (VALUE, link("Metallic", "Value"))  # linked: the core's operation
        graph = {"output": "Material Output", "nodes": {
            "Metallic": node("MATH", {"Value": (VALUE, params["Metallic"]), "Value_001": (VALUE, 0.0),
                                      "Value_002": (VALUE, 0.0)}, {"Value": VALUE},
                             {"operation": "ADD", "use_clamp": False}),
            "P": node("BSDF_PRINCIPLED", inputs, {"BSDF": SHADER}),
            "Material Output": node("OUTPUT_MATERIAL", {"Surface": (SHADER, link("P", "BSDF"))}),
        }}
        desc, _ = material(graph)
        by_type = {}
        for element in desc["elements"]:
            by_type.setdefault(element["type"], []).append(element)
        assert "sheen" in by_type and "principled_sheen" in ops_of(desc["program"])
        for expected in constant:
            got = by_type[expected["type"]].pop(0)
            if "color" in got.get("inputs", {}):
                color = run(desc["program"], got["inputs"]["color"])[0]
                assert color == pytest.approx(expected["color"], abs=1e-5), expected["type"]
            weight = got.get("weight", 1.0) * (run(desc["program"], got["inputs"]["weight"], 1)[0, 0]
                                               if "weight" in got.get("inputs", {}) else 1.0)
            assert weight == pytest.approx(expected.get("weight", 1.0), abs=1e-5), expected["type"]


def materials_defaults():
    return {"Base Color": (0.8, 0.8, 0.8, 1.0), "Subsurface": 0.0, "Subsurface Color": (0.8, 0.8, 0.8, 1.0),
            "Metallic": 0.0, "Specular": 0.5, "Specular Tint": 0.0, "Roughness": 0.5, "Anisotropic": 0.0,
            "Sheen": 0.0, "Sheen Tint": 0.5, "Clearcoat": 0.0, "Clearcoat Roughness": 0.03, "IOR": 1.45, "Transmission": 0.0,
            "Transmission Roughness": 0.0, "Emission": (0.0, 0.0, 0.0, 1.0), "Emission Strength": 1.0,
            "Alpha": 1.0}


def test_environment_world_becomes_a_program_and_a_constant_world_does_not():
    env = node("TEX_ENVIRONMENT", {"Vector": (VECTOR, (0, 0, 0))}, {"Color": RGBA},
               {"image": {"name": "Sky", "path": "/nonexistent/sky.exr", "colorspace": "Linear", "alpha": "STRAIGHT"},
                "interpolation": "Linear", "projection": "EQUIRECTANGULAR"})
    background = node("BACKGROUND", {"Color": (RGBA, link("Env", "Color")), "Strength": (VALUE, 2.0)},
                      {"Background": SHADER})
    graph = {"output": "World Output", "nodes": {
        "Env": env, "Background": background,
        "World Output": node("OUTPUT_WORLD", {"Surface": (SHADER, link("Background", "Background"))})}}
    desc, warnings = world.world_from_graph("Sky", graph)
    assert warnings == [] and "program" in desc and desc["radiance"] >= 0
    assert "geometry" in ops_of(desc["program"])  # the implicit direction
    scene = morpho_core.Scene()
    scene.set_world(desc)  # the missing image is a warning of the scene, not an error
    constant = {"output": "World Output", "nodes": {
        "Background": node("BACKGROUND", {"Color": (RGBA, (0.1, 0.2, 0.3, 1.0)), "Strength": (VALUE, 2.0)},
                           {"Background": SHADER}),
        "World Output": node("OUTPUT_WORLD", {"Surface": (SHADER, link("Background", "Background"))})}}
    desc, _ = world.world_from_graph("Flat", constant)
    assert "program" not in desc and desc["color"] == pytest.approx([0.1, 0.2, 0.3]) and desc["strength"] == 2.0


def test_unsupported_node_in_a_chain_warns_once_and_keeps_the_rest():
    graph = emission_graph(link("Mul", "Value"),
                           Magic=node("TEX_MAGIC", outputs={"Fac": VALUE}),
                           Mul=math("MULTIPLY", link("Magic", "Fac"), 3.0))
    graph["nodes"]["Mul"]["inputs"]["Value"]["value"] = 0.25
    desc, warnings = material(graph)
    assert len(warnings) == 1 and "'Magic'" in warnings[0]
    assert run(desc["program"], desc["elements"][0]["inputs"]["color"])[0] == pytest.approx([0.75] * 3)


def test_compiler_alone_reads_group_constants():
    graph = {"nodes": {"G:Input_1": {"type": "CONSTANT", "kind": "Group socket", "inputs": {},
                                     "outputs": {"Value": (0.2, 0.4, 0.6, 1.0)}, "output_types": {"Value": RGBA},
                                     "properties": {}}}}
    compiler = NodeCompiler(graph)
    value = compiler.node_outputs("G:Input_1")["Value"]
    program = compiler.builder.program()
    assert run(program, value.slot)[0] == pytest.approx([0.2, 0.4, 0.6])


def test_unsupported_shader_node_warns_with_the_documented_message():
    """docs/BLENDER.md, "Nodes Morpho does not evaluate yet": the shader-node message."""
    graph = {"output": "Material Output", "nodes": {
        "Velvet BSDF": {"type": "BSDF_VELVET", "kind": "Velvet BSDF", "inputs": {},
                             "outputs": {}, "output_types": {"BSDF": SHADER}, "properties": {}},
        "Material Output": node("OUTPUT_MATERIAL", {"Surface": (SHADER, link("Velvet BSDF", "BSDF"))})}}
    desc, warnings = materials.material_from_graph("Leaf", graph)
    assert desc["elements"] == []
    assert warnings == ["Material 'Leaf': shader node 'Velvet BSDF' is not supported yet; it contributes nothing"]


def principled_graph(**overrides):
    """Output <- Principled BSDF with the defaults, inputs overridden ((type, value or link)),
    plus the nodes a link names (given as node_<name>=...)."""
    extra = {k[len("node_"):]: v for k, v in overrides.items() if k.startswith("node_")}
    params = dict(materials_defaults())
    params.update({"Anisotropic Rotation": 0.0, "Normal": (0.0, 0.0, 0.0), "Clearcoat Normal": (0.0, 0.0, 0.0),
                   "Tangent": (0.0, 0.0, 0.0)})
    inputs = {k: (RGBA if isinstance(v, tuple) and len(v) == 4 else VECTOR if isinstance(v, tuple) else VALUE, v)
              for k, v in params.items()}
    for key, value in overrides.items():
        if not key.startswith("node_"):
            name = key.replace("_", " ")
            inputs[name] = (inputs[name][0], value)
    nodes = {"P": node("BSDF_PRINCIPLED", inputs, {"BSDF": SHADER}),
             "Material Output": node("OUTPUT_MATERIAL", {"Surface": (SHADER, link("P", "BSDF"))}), **extra}
    return {"output": "Material Output", "nodes": nodes}


def bump_node():
    return node("BUMP", {"Strength": (VALUE, 1.0), "Distance": (VALUE, 0.1), "Height": (VALUE, link("Noise", "Fac")),
                         "Normal": (VECTOR, (0, 0, 0))}, {"Normal": VECTOR}, {"invert": False})


def test_principled_anisotropy_binds_the_default_radial_tangent():
    """Anisotropic > 0 (Cycles 3.4): the specular lobe carries anisotropy and rotation and a
    per-hit tangent, Cycles' default radial tangent about the Generated Z axis when unlinked."""
    desc, warnings = material(principled_graph(Anisotropic=0.6, Anisotropic_Rotation=0.15))
    assert warnings == []
    glossy = next(e for e in desc["elements"] if e["type"] == "glossy")
    assert glossy["anisotropy"] == pytest.approx(0.6) and glossy["rotation"] == pytest.approx(0.15)
    assert "tangent" in glossy["inputs"] and "tangent_radial" in ops_of(desc["program"])
    morpho_core.Scene().add_material(desc)  # the core reads the keys
    # Isotropic: no tangent, no program.
    desc, _ = material(principled_graph())
    glossy = next(e for e in desc["elements"] if e["type"] == "glossy")
    assert "anisotropy" not in glossy and "program" not in desc
    # A linked Tangent (a Tangent node, UV map) is used as it is.
    tangent = node("TANGENT", outputs={"Tangent": VECTOR}, properties={"direction_type": "UV_MAP", "uv_map": "UVMap"})
    desc, _ = material(principled_graph(Anisotropic=0.3, Tangent=link("T", "Tangent"), node_T=tangent))
    assert "tangent_uv" in ops_of(desc["program"]) and "tangent_radial" not in ops_of(desc["program"])
    morpho_core.Scene().add_material(desc)


def test_a_mirror_smooth_anisotropic_principled_renders_as_the_isotropic_mirror():
    """Roughness 0 makes the specular lobe a mirror when the material is added; its per-hit
    tangent (Anisotropic > 0) then has nothing to turn: the render is the isotropic one (it
    stopped with 'std::get: wrong index for variant')."""
    from render_scenes import quad_arrays

    def render(desc):
        scene = morpho_core.Scene()
        v, t = quad_arrays(half=10.0)
        scene.add_instance(scene.add_mesh("floor", v, t), np.eye(4), [scene.add_material(desc)])
        scene.add_light({"type": "SUN", "matrix": np.eye(4), "energy": 2.0, "angle": 0.0})
        scene.set_world({"color": [0.5, 0.5, 0.5]})
        scene.set_camera({"type": "ORTHO", "matrix": np.array([[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 1.0], [0, 0, 0, 1]]),
                          "ortho_scale": 2.0, "resolution_x": 8, "resolution_y": 8, "clip_start": 0.01, "clip_end": 100.0})
        return scene.render({"samples": 2, "integrator": "path", "threads": 1})["combined"]

    anisotropic, _ = material(principled_graph(Anisotropic=0.6, Roughness=0.0))
    isotropic, _ = material(principled_graph(Roughness=0.0))
    assert "tangent" in next(e for e in anisotropic["elements"] if e["type"] == "glossy")["inputs"]
    image = render(anisotropic)
    assert np.isfinite(image).all() and image[..., :3].mean() > 0.0
    assert np.array_equal(image, render(isotropic))


def test_principled_linked_specular_drives_the_fresnel_ior_per_hit():
    desc, _ = material(principled_graph(Specular=link("S", "Value"), node_S=math("MULTIPLY", link("N", "Fac"), 1.0),
                                        node_N=noise()))
    glossy = next(e for e in desc["elements"] if e["type"] == "glossy")
    assert glossy["fresnel"] == "principled_v1" and "ior" in glossy["inputs"]
    # The slot holds Cycles' 2 / (1 - sqrt(0.08 specular)) - 1 of the specular's value.
    ior = run(desc["program"], glossy["inputs"]["ior"], 1)[0, 0]
    assert 1.0 <= ior <= 2.0 / (1.0 - 0.08 ** 0.5) - 1.0 + 1e-6
    morpho_core.Scene().add_material(desc)


def test_clearcoat_takes_its_own_normal_not_the_bumped_one():
    """Cycles: the clearcoat's normal is Clearcoat Normal when linked, else the unbumped shading
    normal, while a linked Normal bends the other lobes."""
    desc, _ = material(principled_graph(Clearcoat=1.0, Normal=link("Bump", "Normal"), node_Bump=bump_node(),
                                        node_Noise=noise()))
    coat = next(e for e in desc["elements"] if e["type"] == "clearcoat")
    assert "normal" in desc and coat["inputs"]["normal"] != desc["normal"]
    assert run(desc["program"], coat["inputs"]["normal"])[0] == pytest.approx([0.0, 0.0, 1.0])  # the geometry normal
    morpho_core.Scene().add_material(desc)
    desc, _ = material(principled_graph(Clearcoat=1.0, Clearcoat_Normal=link("Bump", "Normal"), node_Bump=bump_node(),
                                        node_Noise=noise()))
    coat = next(e for e in desc["elements"] if e["type"] == "clearcoat")
    assert "normal" not in desc and "bump" in ops_of(desc["program"]) and "normal" in coat["inputs"]
    morpho_core.Scene().add_material(desc)
    # Neither linked: nothing per hit.
    desc, _ = material(principled_graph(Clearcoat=1.0))
    assert "program" not in desc


def test_principled_linked_clearcoat_drives_the_coat_not_the_closure_weight():
    """Cycles 3.4: the coat's closure weight (its Glossy Color) is the Principled's mix weight; a
    linked Clearcoat drives the coat, 0.25 x Clearcoat, per hit (the principled_v1 operation)."""
    desc, _ = material(principled_graph(Clearcoat=link("S", "Value"), node_S=math("ADD", 0.3, 0.5)))
    coat = next(e for e in desc["elements"] if e["type"] == "clearcoat")
    assert coat.get("weight", 1.0) == 1.0 and "weight" not in coat.get("inputs", {})
    assert run(desc["program"], coat["inputs"]["clearcoat"], 1)[0, 0] == pytest.approx(0.25 * 0.8)
    morpho_core.Scene().add_material(desc)
