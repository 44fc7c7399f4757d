"""Inside Blender: the clearcoat's share of the light passes with a Clearcoat Normal, Morpho vs
Cycles 3.4. A Principled BSDF with Specular 0 (so the Glossy passes hold the coat alone) and a
clearcoat, its normal a Bump of a Noise texture or the shading normal, on a ground, a cube and a
sphere under a sun (Clearcoat 1, 0.5 and from a Noise texture; and one case without the coat:
the Principled specular alone),
direct light only (Cycles: max bounces 0, light threshold 0, no denoiser, box filter). Each case is
rendered by both engines to a multilayer EXR with the diffuse and glossy passes on:
<out>/<case>_<engine>.exr; results.json holds each case's render errors.

Usage: blender -b --factory-startup --python clearcoat_pass_cases.py -- <out_dir> [case ...]
"""

import math
import os
import sys

import bpy

sys.path.insert(0, os.path.dirname(__file__))
import kit  # noqa: E402

SIZE = (96, 64)
CYCLES_SAMPLES, MORPHO_SAMPLES = 512, 128
PASSES = ("diffuse_direct", "diffuse_color", "glossy_direct", "glossy_color")
MULTILAYER = "OPEN_EXR_MULTILAYER"


def noise_through(tree, scale, node_type, values, sockets, target):
    """Noise Fac (at `scale`) -> a `node_type` node (inputs `values`; in, out `sockets`) -> target."""
    noise = tree.nodes.new("ShaderNodeTexNoise")
    noise.inputs["Scale"].default_value = scale
    node = tree.nodes.new(node_type)
    for key, value in values.items():
        node.inputs[key].default_value = value
    tree.links.new(noise.outputs["Fac"], node.inputs[sockets[0]])
    tree.links.new(node.outputs[sockets[1]], target)


def coat_material(name, color, coat_normal, clearcoat_from_noise=False, **inputs):
    material = bpy.data.materials.new(name)
    material.use_nodes = True
    tree = material.node_tree
    principled = tree.nodes["Principled BSDF"]
    principled.inputs["Base Color"].default_value = (*color, 1.0)
    principled.inputs["Specular"].default_value = 0.0
    principled.inputs["Roughness"].default_value = 0.5
    principled.inputs["Clearcoat"].default_value = 1.0
    principled.inputs["Clearcoat Roughness"].default_value = 0.2
    for key, value in inputs.items():
        principled.inputs[key.replace("_", " ")].default_value = value
    if coat_normal:  # a Bump of a Noise
        noise_through(tree, 4.0, "ShaderNodeBump", {"Strength": 1.0, "Distance": 0.1}, ("Height", "Normal"),
                      principled.inputs["Clearcoat Normal"])
    if clearcoat_from_noise:  # a per-hit Clearcoat: 0.2 + 0.6 noise (about 0.3 .. 0.7)
        noise_through(tree, 3.0, "ShaderNodeMapRange", {"To Min": 0.2, "To Max": 0.8}, ("Value", "Result"),
                      principled.inputs["Clearcoat"])
    return material


def coat_scene(scene, label, coat_normal, inputs):
    kit.add_object(scene, "Ground", kit.plane_mesh("CoatGround", 30.0),
                   material=coat_material(f"CoatGround{label}", (0.6, 0.6, 0.6), coat_normal, **inputs))
    cube = kit.add_object(scene, "Cube", kit.cube_mesh("CoatCube", 1.2), (-1.0, 0.3, 0.6),
                          material=coat_material(f"CoatCube{label}", (0.2, 0.4, 0.8), coat_normal, **inputs))
    cube.rotation_euler = (0.0, 0.0, math.radians(30))
    kit.add_object(scene, "Sphere", kit.sphere_mesh("CoatSphere", 0.7, 96, 48), (1.0, -0.2, 0.7),
                   material=coat_material(f"CoatSphere{label}", (0.8, 0.4, 0.1), coat_normal, **inputs))
    kit.add_camera(scene, (0.0, -6.5, 4.0), (0.0, 0.0, 0.4))
    # A low sun behind the objects: its highlights on the coat sit at grazing view angles, where
    # a Fresnel at the coat's normal and one at the shading normal differ most.
    kit.add_light(scene, "SUN", (-2.0, 4.0, 2.0), energy=4.0, angle=math.radians(3.0))
    for name in PASSES:
        setattr(scene.view_layers[0], f"use_pass_{name}", True)


# case -> (Clearcoat Normal from a bump, other Principled inputs). The last: no coat, the
# Principled specular (tinted, partly metallic) alone in the Glossy passes.
CASES = {
    "sun_coat_normal_passes": (True, {}),
    "sun_coat_smooth_passes": (False, {}),
    # Clearcoat 0.5: Cycles files the closure weight (1.0), not Clearcoat, as Glossy Color.
    "sun_coat_half_passes": (False, {"Clearcoat": 0.5}),
    # Clearcoat from a texture (the core's principled_v1 operation per hit): GlossCol 1.0 still.
    "sun_coat_linked_passes": (False, {"clearcoat_from_noise": True}),
    "sun_specular_passes": (False, {"Clearcoat": 0.0, "Specular": 0.5, "Specular_Tint": 0.5, "Metallic": 0.3}),
}


def main():
    args = kit.script_args()
    out_dir, names = args[0], set(args[1:])
    kit.enable_morpho()
    results = {}
    for name, (coat_normal, inputs) in CASES.items():
        if names and name not in names:
            continue
        scene = kit.new_scene(name, *SIZE)
        coat_scene(scene, name, coat_normal, inputs)
        errors = {}
        kit.configure_cycles(scene, samples=CYCLES_SAMPLES, max_bounces=0)
        scene.cycles.light_sampling_threshold = 0.0
        errors["cycles"] = kit.render_exr(scene, os.path.join(out_dir, f"{name}_cycles.exr"), MULTILAYER)
        scene.render.engine = "MORPHO"
        scene.morpho.samples = MORPHO_SAMPLES
        scene.morpho.max_depth = 0
        scene.morpho.max_bounces = 0
        errors["morpho"] = kit.render_exr(scene, os.path.join(out_dir, f"{name}_morpho.exr"), MULTILAYER)
        results[name] = {"errors": {k: v for k, v in errors.items() if v}}
    kit.write_json(os.path.join(out_dir, "results.json"), results)


main()
