"""Inside Blender (bench/textures_speed.py runs it): a textured room built here, rendered by Morpho
and by Cycles at equal samples, with its image textures and with constant colours instead.

    BLENDER_USER_SCRIPTS=build/addon blender -b --factory-startup --addons morpho --python-exit-code 1 \
        --python bench/textures_speed_render.py -- --images DIR --samples 4 16 --runs 3 [--out-dir DIR]

The scene (no .blend, no downloads; the images are bench/textures_speed.py's): a 40 m floor seen
from 1.2 m high to the horizon (Principled, Base Color from a 4096² PNG, Linear, UVs repeated 10
times, and a tangent-space Normal Map from a 2048² PNG), a back wall and a side wall (a 4096²
TIFF, Cubic), a UV sphere (a 2048² half-float EXR, Linear) and a cube (a 2048² PNG, Cubic); a sun
and a grey world; 4 bounces. "untextured": every Image Texture replaced by an RGB node of its
image's mean colour and the Normal Map unlinked, the rest the same.

Per run, for each sample count, for each variant (textured, untextured), Morpho then Cycles:
interleaved render by render, so a change in the machine's load hits every configuration alike,
after one untimed warm-up render of each (engine, variant) (Cycles' kernels, Morpho's tiled
copies of the images). Cycles is set up as Morpho's path tracer (scene_kit.cycles_as_path_tracer:
CPU, light threshold 0, no adaptive sampling, no denoising, same bounces, fixed seed); both use
Blender's thread count. Each render is timed around bpy.ops.render.render() (the process's user +
system CPU seconds, and wall): export / sync, image loading, BVH, render, result. One line
"@@render {json}" per render; Morpho's Done line precedes its record.
"""
import argparse
import json
import math
import os
import sys

import addon_utils
import bpy

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "bench"))
from render_result import timed_render as render  # noqa: E402

# role -> (file name, colour space, interpolation); bench/textures_speed.py makes the files and
# writes their mean colours (linear) into means.json beside them.
IMAGES = {
    "floor": ("floor_4k.png", "sRGB", "Linear"),
    "floor_normal": ("floor_normal_2k.png", "Non-Color", "Linear"),
    "wall": ("wall_4k.tif", "sRGB", "Cubic"),
    "sphere": ("sphere_2k.exr", "Linear", "Linear"),
    "cube": ("cube_2k.png", "sRGB", "Cubic"),
}


def parse_args():
    argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    parser = argparse.ArgumentParser(prog="blender -b --python bench/textures_speed_render.py --")
    parser.add_argument("--images", required=True)
    parser.add_argument("--samples", type=int, nargs="+", default=[4, 16])
    parser.add_argument("--runs", type=int, default=3)
    parser.add_argument("--width", type=int, default=480)
    parser.add_argument("--height", type=int, default=270)
    parser.add_argument("--threads", type=int, default=2)
    parser.add_argument("--bounces", type=int, default=4)
    parser.add_argument("--out-dir", help="save every render's Combined here (.npy)")
    parser.add_argument("--engines", nargs="+", default=["MORPHO", "CYCLES"])
    parser.add_argument("--variants", nargs="+", default=["textured", "untextured"], help="textured, untextured")
    return parser.parse_args(argv)


def scale_uvs(mesh, su, sv=None):
    """Repeats the image su times across u and sv (default su) times along v."""
    sv = su if sv is None else sv
    for loop in mesh.uv_layers.active.data:
        loop.uv = (loop.uv[0] * su, loop.uv[1] * sv)


class TexturedMaterial:
    """A Principled BSDF whose Base Color (and Normal) come from images or from constant colours."""

    def __init__(self, name, images_dir, means, role, normal_role=None, roughness=0.5):
        self.material = bpy.data.materials.new(name)
        self.material.use_nodes = True
        tree = self.material.node_tree
        self.links = tree.links
        self.bsdf = tree.nodes["Principled BSDF"]
        self.bsdf.inputs["Roughness"].default_value = roughness
        self.image = self._image_node(tree, images_dir, role)
        self.constant = tree.nodes.new("ShaderNodeRGB")
        self.constant.outputs[0].default_value = (*means[role], 1.0)
        self.normal_map = None
        if normal_role:
            self.normal_image = self._image_node(tree, images_dir, normal_role)
            self.normal_map = tree.nodes.new("ShaderNodeNormalMap")
            self.normal_map.uv_map = "UVMap"
            self.links.new(self.normal_image.outputs["Color"], self.normal_map.inputs["Color"])

    @staticmethod
    def _image_node(tree, images_dir, role):
        filename, colorspace, interpolation = IMAGES[role]
        node = tree.nodes.new("ShaderNodeTexImage")
        node.image = bpy.data.images.load(os.path.join(images_dir, filename), check_existing=True)
        node.image.colorspace_settings.name = colorspace
        node.interpolation = interpolation
        return node

    def set_textured(self, textured):
        source = self.image.outputs["Color"] if textured else self.constant.outputs[0]
        self.links.new(source, self.bsdf.inputs["Base Color"])
        if self.normal_map is not None:
            if textured:
                self.links.new(self.normal_map.outputs["Normal"], self.bsdf.inputs["Normal"])
            else:
                for link in list(self.bsdf.inputs["Normal"].links):
                    self.links.remove(link)


def build_scene(args, means):
    scene = bpy.context.scene
    for obj in list(bpy.data.objects):
        bpy.data.objects.remove(obj)
    materials = []

    def add(obj, material):
        obj.data.materials.append(material.material)
        materials.append(material)

    bpy.ops.mesh.primitive_plane_add(size=40.0, location=(0.0, 10.0, 0.0))
    floor = bpy.context.object
    scale_uvs(floor.data, 10.0)
    add(floor, TexturedMaterial("floor", args.images, means, "floor", normal_role="floor_normal", roughness=0.4))
    wall_material = TexturedMaterial("wall", args.images, means, "wall", roughness=0.8)
    bpy.ops.mesh.primitive_plane_add(size=1.0, location=(0.0, 30.0, 4.0), rotation=(math.pi / 2, 0.0, 0.0))
    back = bpy.context.object
    back.scale = (40.0, 8.0, 1.0)
    scale_uvs(back.data, 8.0, 1.6)  # square texels: 5 m per repeat both ways
    add(back, wall_material)
    bpy.ops.mesh.primitive_plane_add(size=1.0, location=(-6.0, 10.0, 4.0), rotation=(math.pi / 2, 0.0, math.pi / 2))
    side = bpy.context.object
    side.scale = (40.0, 8.0, 1.0)
    scale_uvs(side.data, 8.0, 1.6)
    add(side, wall_material)
    bpy.ops.mesh.primitive_uv_sphere_add(radius=1.0, location=(1.2, 4.0, 1.0), segments=64, ring_count=32)
    bpy.ops.object.shade_smooth()
    add(bpy.context.object, TexturedMaterial("sphere", args.images, means, "sphere", roughness=0.3))
    bpy.ops.mesh.primitive_cube_add(size=1.4, location=(-1.8, 6.0, 0.7), rotation=(0.0, 0.0, 0.5))
    add(bpy.context.object, TexturedMaterial("cube", args.images, means, "cube", roughness=0.6))

    bpy.ops.object.light_add(type="SUN", rotation=(math.radians(50.0), 0.0, math.radians(30.0)))
    bpy.context.object.data.energy = 3.0
    bpy.context.object.data.angle = 0.0
    world = bpy.data.worlds.new("grey")
    world.use_nodes = True
    world.node_tree.nodes["Background"].inputs["Color"].default_value = (0.3, 0.32, 0.35, 1.0)
    scene.world = world
    bpy.ops.object.camera_add(location=(0.0, -3.0, 1.2), rotation=(math.radians(85.0), 0.0, 0.0))
    scene.camera = bpy.context.object
    scene.camera.data.lens = 24.0
    scene.camera.data.clip_end = 1000.0

    scene.render.resolution_x, scene.render.resolution_y = args.width, args.height
    scene.render.resolution_percentage = 100
    scene.render.threads_mode = "FIXED"
    scene.render.threads = args.threads
    scene.render.use_persistent_data = False
    morpho = scene.morpho
    morpho.integrator = "PATH"
    morpho.mode = "rgb"
    morpho.threads = 0
    for name in ("max_bounces", "diffuse_bounces", "glossy_bounces", "transmission_bounces"):
        setattr(morpho, name, args.bounces)
    morpho.sample_clamp_direct = morpho.sample_clamp_indirect = 0.0
    return scene, materials


def main():
    args = parse_args()
    if addon_utils.enable("morpho", default_set=True) is None:
        raise SystemExit("the Morpho add-on could not be enabled: set BLENDER_USER_SCRIPTS to build/addon")
    with open(os.path.join(args.images, "means.json")) as f:
        means = json.load(f)
    scene, materials = build_scene(args, means)
    common = {"width": args.width, "height": args.height, "threads": args.threads, "bounces": args.bounces}
    variants = args.variants
    for variant in variants:   # warm-up: Cycles' kernels, Morpho's tiled copies of the images
        for material in materials:
            material.set_textured(variant == "textured")
        for engine in args.engines:
            render(scene, engine, 1, 0)
    for run in range(args.runs):
        for samples in args.samples:
            for variant in variants:
                for material in materials:
                    material.set_textured(variant == "textured")
                for engine in args.engines:
                    save = None
                    if args.out_dir:
                        os.makedirs(args.out_dir, exist_ok=True)
                        save = os.path.join(args.out_dir, f"{engine.lower()}_{variant}_{samples}_{run}.npy")
                    seconds, cpu = render(scene, engine, samples, run, save=save)
                    print("@@render " + json.dumps(dict(common, engine=engine, variant=variant, samples=samples, run=run,
                                                        seconds=seconds, cpu_seconds=cpu,
                                                        load=os.getloadavg()[0])), flush=True)


main()
