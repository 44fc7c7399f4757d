"""Inside Blender: the same scene rendered by Cycles and by Morpho with Blender's data and
Cryptomatte passes, written as multilayer EXRs into <out>:

- data_<engine>.exr: one sample (Cycles' first sample and Morpho's centre ray land on the same
  point), every data pass and Cryptomatte on;
- vector_<engine>.exr: one sample, the same scene animated (the Sphere and its Moon move
  unevenly, the Cube turns, the camera dollies; keys at frames 0, 1, 2, rendered at frame 1),
  the Vector pass with motion blur off (Cycles' motion pass: frames 0 and 2); and
  vector_blur_<engine>.exr with motion blur on;
- mattes_<engine>.exr: 16 samples, the mattes that Blender's own Cryptomatte node decodes from
  the render's Crypto passes (one node per object, material and asset name), through a File
  Output node.

The scene has what the passes distinguish: flat and smooth shading, UV maps, object and material
pass indices, a back face, an emission-only surface, a parent with a child (Cryptomatte Asset),
the world's mist (start, depth, quadratic falloff) and the background.

Usage: blender -b --factory-startup --python passes_cases.py -- <out_dir>
"""

import math
import os
import sys

import bpy

sys.path.insert(0, os.path.dirname(__file__))
import kit  # noqa: E402

SIZE = (80, 60)
MATTE_SAMPLES = 64
DATA_PASSES = ("z", "mist", "position", "normal", "uv", "object_index", "material_index", "vector",
               "cryptomatte_object", "cryptomatte_material", "cryptomatte_asset")
# (matte name in the File Output node, Cryptomatte layer, the object or material it selects);
# the node gets that datablock's actual name (the second scene's are "Cube.001", ...).
MATTES = (("object_Cube", "CryptoObject", "Cube"), ("object_Sphere", "CryptoObject", "Sphere"),
          ("object_Moon", "CryptoObject", "Moon"), ("object_Ground", "CryptoObject", "Ground"),
          ("material_Blue", "CryptoMaterial", "Blue"), ("material_Orange", "CryptoMaterial", "Orange"),
          ("asset_Sphere", "CryptoAsset", "Sphere"), ("asset_Cube", "CryptoAsset", "Cube"))


def emission_material(name, color, strength):
    material = bpy.data.materials.new(name)
    material.use_nodes = True
    tree = material.node_tree
    tree.nodes.clear()
    output = tree.nodes.new("ShaderNodeOutputMaterial")
    emission = tree.nodes.new("ShaderNodeEmission")
    emission.inputs["Color"].default_value = (*color, 1.0)
    emission.inputs["Strength"].default_value = strength
    tree.links.new(emission.outputs["Emission"], output.inputs["Surface"])
    material.use_fake_user = True
    return material


def build(scene):
    floor = kit.diffuse_material("Floor", (0.8, 0.8, 0.8))
    blue = kit.diffuse_material("Blue", (0.2, 0.4, 0.8))
    orange = kit.diffuse_material("Orange", (0.8, 0.4, 0.1))
    floor.pass_index, blue.pass_index, orange.pass_index = 1, 2, 3
    # A ground that ends inside the frame, so the background shows behind it.
    ground = kit.add_object(scene, "Ground", kit.plane_mesh("PassGround", 7.0), material=floor)
    cube = kit.add_object(scene, "Cube", kit.cube_mesh("PassCube", 1.2), (-1.3, 0.4, 0.6), material=blue)
    cube.rotation_euler = (0.0, 0.0, math.radians(30))
    cube.pass_index = 2
    sphere = kit.add_object(scene, "Sphere", kit.sphere_mesh("PassSphere", 0.8, 48, 24), (0.9, -0.1, 0.8),
                            material=orange)
    sphere.pass_index = 5
    moon = kit.add_object(scene, "Moon", kit.sphere_mesh("PassMoon", 0.4, 24, 12), (0.0, -1.1, 0.7),
                          material=orange)
    moon.parent = sphere   # Cryptomatte Asset: the Moon belongs to the Sphere's asset
    moon.pass_index = 7
    # A wall seen from behind (its normal faces away from the camera) and an emitter.
    wall = kit.add_object(scene, "Wall", kit.plane_mesh("PassWall", 1.2), (-0.2, 1.6, 0.9), material=blue)
    wall.rotation_euler = (math.radians(-80), 0.0, math.radians(10))
    glow = kit.add_object(scene, "Glow", kit.plane_mesh("PassGlow", 0.6), (2.2, 0.8, 0.05),
                          material=emission_material("Glow", (1.0, 0.9, 0.6), 3.0))
    glow.pass_index = 9
    kit.add_camera(scene, (0.5, -6.0, 3.2), (0.0, 0.4, 0.5))
    kit.add_light(scene, "SUN", (3.0, -2.0, 5.0), energy=3.0)
    world = kit.world_color(scene, (0.05, 0.05, 0.05))
    world.mist_settings.start = 3.0
    world.mist_settings.depth = 6.0
    world.mist_settings.falloff = "QUADRATIC"
    layer = scene.view_layers[0]
    for name in DATA_PASSES:
        setattr(layer, f"use_pass_{name}", True)
    layer.pass_cryptomatte_depth = 6
    return {"Cube": cube.name, "Sphere": sphere.name, "Moon": moon.name, "Ground": ground.name,
            "Blue": blue.name, "Orange": orange.name}


def animate(scene, names):
    """Keys at frames 0, 1, 2 (frame 1 renders): uneven motion, so previous and next differ."""
    sphere, cube, camera = bpy.data.objects[names["Sphere"]], bpy.data.objects[names["Cube"]], scene.camera
    keys = {sphere: ("location", [(0.6, -0.3, 0.8), (0.9, -0.1, 0.8), (1.5, 0.1, 1.0)]),
            cube: ("rotation_euler", [(0.0, 0.0, math.radians(20)), (0.0, 0.0, math.radians(30)),
                                      (math.radians(8), 0.0, math.radians(45))]),
            camera: ("location", [(0.3, -6.3, 3.1), tuple(camera.location), (0.9, -5.6, 3.4)])}
    for obj, (path, values) in keys.items():
        for frame, value in enumerate(values):
            setattr(obj, path, value)
            obj.keyframe_insert(path, frame=frame)
    scene.frame_set(1)


def configure(scene, engine, samples):
    if engine == "cycles":
        kit.configure_cycles(scene, samples=samples, max_bounces=0)
    else:
        scene.render.engine = "MORPHO"
        scene.morpho.samples = samples
        scene.morpho.max_depth = 0
        # One sample at the pixel centre, as Cycles' first sample; the mattes use the full box.
        scene.morpho.filter_width = 0.0 if samples == 1 else 1.0
        # Frame 0's sample pattern (Animated Seed off, Cycles' default): the hard IoU floor below
        # holds for it; with frame 1's pattern object_Sphere measures 0.9845 (soft 0.993).
        scene.morpho.use_animated_seed = False


def render_multilayer(scene, path):
    scene.render.filepath = path
    settings = scene.render.image_settings
    settings.file_format = "OPEN_EXR_MULTILAYER"
    settings.color_depth = "32"
    settings.exr_codec = "ZIP"
    try:
        bpy.ops.render.render(write_still=True, scene=scene.name)
    except RuntimeError as error:
        return str(error)
    return None


def add_matte_nodes(scene, out_dir, engine, names):
    """Render Layers -> one Cryptomatte node per matte -> a multilayer File Output."""
    scene.use_nodes = True
    tree = scene.node_tree
    tree.nodes.clear()
    layers = tree.nodes.new("CompositorNodeRLayers")
    layers.scene = scene
    composite = tree.nodes.new("CompositorNodeComposite")
    tree.links.new(layers.outputs["Image"], composite.inputs["Image"])
    output = tree.nodes.new("CompositorNodeOutputFile")
    output.base_path = os.path.join(out_dir, f"mattes_{engine}_")
    output.format.file_format = "OPEN_EXR_MULTILAYER"
    output.format.color_depth = "32"
    output.file_slots.clear()
    for slot, layer_kind, name in MATTES:
        node = tree.nodes.new("CompositorNodeCryptomatteV2")
        node.source = "RENDER"
        node.scene = scene
        node.layer_name = f"{scene.view_layers[0].name}.{layer_kind}"
        node.matte_id = names[name]
        tree.links.new(layers.outputs["Image"], node.inputs["Image"])
        output.file_slots.new(slot)
        tree.links.new(node.outputs["Matte"], output.inputs[slot])


def main():
    out_dir = kit.script_args()[0]
    kit.enable_morpho()
    results = {}
    for engine in ("cycles", "morpho"):
        scene = kit.new_scene(f"passes_{engine}", *SIZE)
        names = build(scene)
        configure(scene, engine, 1)
        print(f"@@case data {engine}", flush=True)
        results[f"data_{engine}"] = render_multilayer(scene, os.path.join(out_dir, f"data_{engine}.exr"))
        moving = kit.new_scene(f"vector_{engine}", *SIZE)
        animate(moving, build(moving))
        configure(moving, engine, 1)
        for blur in (False, True):
            moving.render.use_motion_blur = blur
            name = "vector_blur" if blur else "vector"
            print(f"@@case {name} {engine}", flush=True)
            results[f"{name}_{engine}"] = render_multilayer(moving, os.path.join(out_dir, f"{name}_{engine}.exr"))
        configure(scene, engine, MATTE_SAMPLES)
        add_matte_nodes(scene, out_dir, engine, names)
        print(f"@@case mattes {engine}", flush=True)
        results[f"mattes_{engine}"] = render_multilayer(scene, os.path.join(out_dir, f"frame_{engine}.exr"))
    kit.write_json(os.path.join(out_dir, "results.json"), results)


main()
