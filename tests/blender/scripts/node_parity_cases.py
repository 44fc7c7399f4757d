"""Inside Blender: node parity with Cycles. Every case is a small node tree feeding an Emission
shader on its own tile (a unit plane, or a smooth dome where normals matter), all tiles in one
scene seen from above by an orthographic camera, so each pixel is the node's value there. The
scene renders once with Cycles (16 samples inside a 0.01 px box: the pixel centre) and once with
Morpho (pixel centres), both as float EXR with the Standard view transform.

Coordinates that drive a case are snapped to pixel centres (floor(x * 24) + 0.5) / 24, so both
renderers evaluate the node at the same point whatever their sub-pixel sampling: Cycles' samples
stray up to a few hundredths of a pixel from the centre. Cases that read the shading point
themselves (coordinates, geometry, normals, attributes) are smooth at the pixel scale.

Writes <out>/cycles.npy, <out>/morpho.npy (row 0 = top) and results.json: the tile of every
case in pixels, the render errors and Morpho's warnings.

Usage: blender -b --factory-startup --python node_parity_cases.py -- <out_dir> [case ...]
"""


import os
import sys

import bpy

sys.path.insert(0, os.path.dirname(__file__))
import kit  # noqa: E402
from node_parity_color_cases import (  # noqa: E402
    BLEND_MODES, MATH_OPS, VECTOR_OPS, blackbody_case, clamp_case, color_node, combine_case, curves_case,
    group_case, hsv_case, map_range_case, mapping_case, math_case, mix_case, mix_float_vector, ramp_alpha,
    ramp_case, rgb_case, separate_case, value_case, vector_math_case, wavelength_case)
from node_parity_geometry_cases import (  # noqa: E402
    attribute_case, bump_case, dome_mesh, flat_mesh, fresnel_case, geometry_case, layer_weight_case,
    normal_map_case, texcoord_case, tilted_mesh)
from node_parity_texture_cases import (  # noqa: E402
    checker_case, environment_case, gradient_case, image_case, make_images, noise_case, voronoi_case)
from node_parity_tree import TILE_PIXELS, Tree  # noqa: E402

COLUMNS = 16
CYCLES_SAMPLES = 64


# name -> (mesh: "flat", "dome", "steep", "tilted" or "flipped", builder)
CASES = {"value": ("flat", value_case), "rgb": ("flat", rgb_case), "group_reroute_mute": ("flat", group_case)}
CASES.update({f"math_{op.lower()}": ("flat", math_case(op)) for op in MATH_OPS})
CASES["math_clamped"] = ("flat", lambda t: t.math("MULTIPLY", t.xyz()[0], 1.7, clamp=True))
CASES.update({f"vector_math_{op.lower()}": ("flat", vector_math_case(op)) for op in VECTOR_OPS})
CASES.update({f"mix_{mode.lower()}": ("flat", mix_case(mode)) for mode in BLEND_MODES})
CASES.update({f"mix_clamped_{mode.lower()}": ("flat", mix_case(mode, clamp=True)) for mode in ("ADD", "DODGE", "LINEAR_LIGHT")})
CASES.update({f"mix_node_{mode.lower()}": ("flat", mix_case(mode, clamp=True, legacy=False)) for mode in ("MIX", "BURN", "SOFT_LIGHT")})
CASES.update({
    "mix_float": ("flat", mix_float_vector("FLOAT")),
    "mix_vector": ("flat", mix_float_vector("VECTOR")),
    "mix_vector_non_uniform": ("flat", mix_float_vector("VECTOR", "NON_UNIFORM")),
})
CASES.update({f"map_range_{i.lower()}": ("flat", map_range_case(i)) for i in ("LINEAR", "STEPPED", "SMOOTHSTEP", "SMOOTHERSTEP")})
CASES.update({f"map_range_vector_{i.lower()}": ("flat", map_range_case(i, vector=True)) for i in ("LINEAR", "STEPPED", "SMOOTHERSTEP")})
CASES["map_range_unclamped"] = ("flat", map_range_case("LINEAR", clamp=False))
CASES.update({f"clamp_{c.lower()}": ("flat", clamp_case(c)) for c in ("MINMAX", "RANGE")})
CASES["clamp_minmax_ordered"] = ("flat", clamp_case("MINMAX", 0.25, 0.8))
CASES.update({
    "invert": ("flat", color_node("ShaderNodeInvert", Fac=0.8, Color="color")),
    "hue_saturation": ("flat", hsv_case),
    "bright_contrast": ("flat", color_node("ShaderNodeBrightContrast", Color="color", Bright=0.1, Contrast="x")),
    "gamma": ("flat", color_node("ShaderNodeGamma", Color="color", Gamma="y")),
    "rgb_to_bw": ("flat", color_node("ShaderNodeRGBToBW", Color="color")),
    "blackbody": ("flat", blackbody_case),
    "wavelength": ("flat", wavelength_case),
    "separate_rgb_g": ("flat", separate_case("ShaderNodeSeparateRGB", "G")),
    "separate_xyz_x": ("flat", lambda t: t.node("ShaderNodeSeparateXYZ", {"Vector": t.signed_vector()}).outputs["X"]),
    "separate_hsv_h": ("flat", separate_case("ShaderNodeSeparateHSV", "H")),
    "separate_hsv_s": ("flat", separate_case("ShaderNodeSeparateHSV", "S")),
    "separate_color_hsl_l": ("flat", separate_case("ShaderNodeSeparateColor", "Blue", "HSL")),
    "combine_rgb": ("flat", combine_case("ShaderNodeCombineRGB")),
    "combine_xyz": ("flat", combine_case("ShaderNodeCombineXYZ")),
    "combine_hsv": ("flat", combine_case("ShaderNodeCombineHSV")),
    "combine_color_hsl": ("flat", combine_case("ShaderNodeCombineColor", "HSL")),
    "color_ramp_alpha": ("flat", ramp_alpha),
    "rgb_curves": ("flat", curves_case("ShaderNodeRGBCurve")),
    "vector_curves": ("flat", curves_case("ShaderNodeVectorCurve")),
    "float_curve": ("flat", curves_case("ShaderNodeFloatCurve")),
})
CASES.update({f"color_ramp_{i.lower()}": ("flat", ramp_case(i)) for i in ("LINEAR", "EASE", "CONSTANT", "B_SPLINE", "CARDINAL")})
CASES["color_ramp_hsv"] = ("flat", ramp_case("LINEAR", "HSV"))
CASES.update({f"mapping_{v.lower()}": ("flat", mapping_case(v)) for v in ("POINT", "TEXTURE", "VECTOR", "NORMAL")})
CASES.update({f"texcoord_{o.lower()}": ("dome", texcoord_case(o)) for o in ("Generated", "UV", "Object", "Normal", "Camera", "Window", "Reflection")})
CASES.update({f"texcoord_{o.lower()}_negative": ("dome", texcoord_case(o, True)) for o in ("Object", "Normal", "Reflection")})
CASES.update({
    "uv_map_named": ("flat", attribute_case("UVMAP", "Rotated", "UV")),
    "color_attribute": ("flat", attribute_case("VERTEX_COLOR", "Col", "Color")),
    "color_attribute_alpha": ("flat", attribute_case("VERTEX_COLOR", "Col", "Alpha")),
    "attribute_color": ("flat", attribute_case("ATTRIBUTE", "Col", "Color")),
    "attribute_fac": ("flat", attribute_case("ATTRIBUTE", "Weight", "Fac")),
    "attribute_uv": ("flat", attribute_case("ATTRIBUTE", "Rotated", "Vector")),
})
CASES.update({f"geometry_{o.lower().replace(' ', '_')}": ("dome", geometry_case(o)) for o in ("Position", "Normal", "Incoming")})
CASES.update({
    # Per-triangle values (the true normal) on one plane: on the dome they jump at every edge.
    "geometry_true_normal": ("tilted", geometry_case("True Normal")),
    "geometry_backfacing": ("tilted", geometry_case("Backfacing")),
    "geometry_backfacing_flipped": ("flipped", geometry_case("Backfacing")),
    "geometry_normal_flipped": ("flipped", geometry_case("Normal")),
    "fresnel_flipped": ("flipped", lambda t: t.node("ShaderNodeFresnel", {"IOR": 1.6}).outputs[0]),
})
CASES.update({f"geometry_{o.lower().replace(' ', '_')}_negative": ("dome", geometry_case(o, True)) for o in ("Position", "Normal")})
CASES.update({
    # Fresnel barely changes below 40 degrees: a steep dome (up to 67 degrees).
    "layer_weight_fresnel": ("steep", layer_weight_case("Fresnel", 0.3)),
    "layer_weight_facing": ("dome", layer_weight_case("Facing", 0.7)),
    "fresnel": ("steep", fresnel_case),
    "normal_map_tangent": ("dome", normal_map_case("TANGENT")),
    "normal_map_object": ("dome", normal_map_case("OBJECT")),
    "normal_map_world": ("dome", normal_map_case("WORLD")),
    "bump": ("flat", bump_case(False)),
    "bump_invert_dome": ("dome", bump_case(True)),
})
CASES.update({
    "noise_1d": ("flat", noise_case("1D")),
    "noise_2d": ("flat", noise_case("2D", detail=3.5)),
    "noise_3d": ("flat", noise_case("3D")),
    "noise_3d_color": ("flat", noise_case("3D", output="Color", detail=1.0)),
    "noise_3d_distorted": ("flat", noise_case("3D", detail=1.5, distortion=1.2, roughness=0.7)),
    "noise_4d": ("flat", noise_case("4D", detail=0.0)),
    "noise_4d_color": ("flat", noise_case("4D", detail=1.0, output="Color", distortion=0.4)),
    "noise_default_vector": ("flat", noise_case("3D", detail=0.0, scale=1.5, default_vector=True)),
    # Unsnapped UV on an image that is linear in x and y: smooth at the pixel scale.
    "image_default_vector": ("flat", lambda t: t.image("smooth", extension="EXTEND").outputs["Color"]),
})
CASES.update({f"voronoi_{f.lower()}": ("flat", voronoi_case(f)) for f in ("F1", "F2", "SMOOTH_F1", "DISTANCE_TO_EDGE", "N_SPHERE_RADIUS")})
CASES.update({
    "voronoi_f1_color": ("flat", voronoi_case("F1", output="Color")),
    "voronoi_f1_position": ("flat", voronoi_case("F1", output="Position")),
    "voronoi_2d_manhattan": ("flat", voronoi_case("F1", "2D", "MANHATTAN")),
    "voronoi_1d_w": ("flat", voronoi_case("F1", "1D", output="W")),
    "voronoi_4d_chebychev": ("flat", voronoi_case("F1", "4D", "CHEBYCHEV")),
    "voronoi_3d_minkowski_f2": ("flat", voronoi_case("F2", "3D", "MINKOWSKI")),
    "checker": ("flat", checker_case),
})
CASES.update({f"gradient_{g.lower()}": ("flat", gradient_case(g)) for g in ("LINEAR", "QUADRATIC", "EASING", "DIAGONAL", "SPHERICAL", "QUADRATIC_SPHERE", "RADIAL")})
CASES.update({
    "image_linear": ("flat", image_case("png")),
    "image_closest": ("flat", image_case("png", "Closest")),
    "image_cubic": ("flat", image_case("png", "Cubic")),
    "image_alpha": ("flat", image_case("png", output="Alpha")),
    "image_repeat": ("flat", image_case("png", tiled=True)),
    "image_extend": ("flat", image_case("png", extension="EXTEND", tiled=True)),
    "image_clip": ("flat", image_case("png", extension="CLIP", tiled=True)),
    "image_exr_non_color": ("flat", image_case("exr")),
    "image_packed": ("flat", image_case("packed")),
    "image_grey": ("flat", image_case("grey")),
    "image_missing": ("flat", image_case("missing")),
    "environment_equirect": ("flat", environment_case),
})


def build_scene(names, out_dir):
    scene = kit.reset_startup_scene()
    images = make_images(out_dir)
    meshes = {"flat": flat_mesh(), "dome": dome_mesh(), "steep": dome_mesh(0.6, "ParitySteepDome"),
              "tilted": tilted_mesh(), "flipped": tilted_mesh(True)}
    tiles = {}
    for index, name in enumerate(names):
        mesh_kind, build = CASES[name]
        material = bpy.data.materials.new(f"case_{name}")
        material.use_nodes = True
        material.node_tree.nodes.clear()
        tree = Tree(material, images)
        output = tree.node("ShaderNodeOutputMaterial")
        emission = tree.node("ShaderNodeEmission", {"Strength": 1.0})
        tree.links.new(build(tree), emission.inputs["Color"])
        tree.links.new(emission.outputs[0], output.inputs["Surface"])
        column, row = index % COLUMNS, index // COLUMNS
        obj = bpy.data.objects.new(f"tile_{name}", meshes[mesh_kind])
        obj.location = (column + 0.5, -(row + 0.5), 0.0)
        scene.collection.objects.link(obj)
        # Each tile its own material on a shared mesh: an object-linked slot.
        obj.material_slots[0].link = "OBJECT"
        obj.material_slots[0].material = material
        tiles[name] = [column * TILE_PIXELS, row * TILE_PIXELS, TILE_PIXELS, TILE_PIXELS]
    columns = min(COLUMNS, len(names))
    rows = (len(names) + COLUMNS - 1) // COLUMNS
    scene.render.resolution_x, scene.render.resolution_y = columns * TILE_PIXELS, rows * TILE_PIXELS
    camera = kit.add_camera(scene, (columns / 2.0, -rows / 2.0, 5.0), (columns / 2.0, -rows / 2.0, 0.0),
                            type="ORTHO", ortho_scale=float(max(columns, rows)))
    camera.rotation_euler = (0.0, 0.0, 0.0)
    return scene, tiles


def configure_cycles(scene):
    kit.configure_cycles(scene, samples=CYCLES_SAMPLES, max_bounces=0)
    scene.cycles.pixel_filter_type = "GAUSSIAN"  # a Box filter is always 1 px wide in Cycles
    scene.cycles.filter_width = 0.01
    scene.cycles.use_denoising = False


def configure_morpho(scene):
    scene.render.engine = "MORPHO"
    scene.morpho.samples = 1
    scene.morpho.filter_width = 0.0
    scene.morpho.max_depth = 0


def world_scene(images):
    """A world node tree seen directly by a perspective camera: Environment Texture (equirect,
    Blender's direction convention) mixed with a Gradient of the direction's z, strength 1.5."""
    scene = kit.new_scene("ParityWorld", 96, 64)
    kit.add_camera(scene, (0.0, 0.0, 0.0), (1.0, 0.6, 0.25), name="WorldCamera", lens=18.0)
    world = bpy.data.worlds.new("ParityWorld")
    world.use_nodes = True
    tree = world.node_tree
    tree.nodes.clear()
    output = tree.nodes.new("ShaderNodeOutputWorld")
    background = tree.nodes.new("ShaderNodeBackground")
    background.inputs["Strength"].default_value = 1.5
    environment = tree.nodes.new("ShaderNodeTexEnvironment")
    environment.image = images["sky"]
    coordinates = tree.nodes.new("ShaderNodeTexCoord")
    gradient = tree.nodes.new("ShaderNodeTexGradient")
    gradient.gradient_type = "QUADRATIC_SPHERE"
    mix = tree.nodes.new("ShaderNodeMixRGB")
    mix.blend_type = "MULTIPLY"
    mix.inputs["Color2"].default_value = (0.2, 0.5, 1.0, 1.0)
    tree.links.new(coordinates.outputs["Generated"], gradient.inputs["Vector"])
    tree.links.new(environment.outputs["Color"], mix.inputs["Color1"])
    tree.links.new(gradient.outputs["Fac"], mix.inputs["Fac"])
    tree.links.new(mix.outputs["Color"], background.inputs["Color"])
    tree.links.new(background.outputs[0], output.inputs["Surface"])
    scene.world = world
    return scene


def render_both(scene, out_dir, prefix):
    return kit.render_with_engines(scene, out_dir, prefix, {"cycles": configure_cycles, "morpho": configure_morpho})


def main():
    args = kit.script_args()
    out_dir, requested = args[0], args[1:]
    kit.enable_morpho()
    names = [n for n in CASES if not requested or n in requested]
    scene, tiles = build_scene(names, out_dir)
    errors = render_both(scene, out_dir, "")
    world_errors = render_both(world_scene({"sky": bpy.data.images["ParitySky"]}), out_dir, "world_")
    kit.write_json(os.path.join(out_dir, "results.json"), {"tiles": tiles, "errors": errors,
                                                           "world_errors": world_errors})


main()
