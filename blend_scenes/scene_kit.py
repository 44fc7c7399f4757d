"""What every scene script shares, inside Blender: the command line, enabling Morpho, meshes
from meshkit.Polygons, the D65 sun, the sky, image files and the HDR world, cameras, triangle
counts and saving.

Command line of every scene script (after Blender's `--`):
    --output path.blend [--resolution-percentage P] [--samples N] [--no-insect]
    [--width W --height H]   (override the scene's resolution, e.g. for a quick test)
    [--texture-dir DIR]      (where textured scenes write their images; default: the
                              output's folder / textures)
"""

import argparse
import math
import os

import addon_utils
import bpy
import numpy as np
from mathutils import Matrix, Vector

INSECT_COLLECTION = "Insect"
PLANT_COLLECTION = "Plant"
INSECT_PASS_INDEX = 1      # object index of the insect (Blender's pass_index)
RENDERED_TYPES = {"MESH", "FONT", "CURVE"}


def parse_args(argv, description, samples, extra=None):
    parser = argparse.ArgumentParser(prog="blender -b --python <scene>.py --",
                                     description=description)
    parser.add_argument("--output", required=True, help="the .blend file to write")
    parser.add_argument("--resolution-percentage", type=int, default=100,
                        help="Blender's Output > Resolution %% (default 100)")
    parser.add_argument("--samples", type=int, default=samples,
                        help=f"Morpho samples per pixel (default {samples})")
    parser.add_argument("--no-insect", action="store_true",
                        help="leave the insect out (the paper's Table 1 'without insect' scenes)")
    parser.add_argument("--width", type=int, help="override the scene's resolution")
    parser.add_argument("--height", type=int, help="override the scene's resolution")
    parser.add_argument("--texture-dir", help="where textured scenes write their images "
                        "(default: the output's folder / textures)")
    if extra:
        extra(parser)
    args = parser.parse_args(argv)
    if args.resolution_percentage < 1 or args.samples < 1:
        parser.error("--resolution-percentage and --samples must be at least 1")
    return args


def script_argv():
    import sys
    return sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []


def enable_morpho():
    if addon_utils.enable("morpho", default_set=True) is None:
        raise RuntimeError("the Morpho add-on could not be enabled: set BLENDER_USER_SCRIPTS to "
                           "the build's addon folder (build/addon)")


def core():
    """The compiled render core shipped inside the add-on (film presets, reference spectra)."""
    from morpho.core_loader import load_core
    return load_core()


def empty_scene():
    """The current scene with everything removed, data blocks included (scripts may build
    several scenes in one Blender)."""
    scene = bpy.context.scene
    for collection in (bpy.data.objects, bpy.data.meshes, bpy.data.materials, bpy.data.lights,
                       bpy.data.cameras, bpy.data.worlds, bpy.data.curves, bpy.data.images):
        for block in list(collection):
            if getattr(block, "type", None) not in ("RENDER_RESULT", "COMPOSITING"):   # Blender's own
                collection.remove(block)
    for child in list(scene.collection.children):
        bpy.data.collections.remove(child)
    return scene


def collection(scene, name):
    block = bpy.data.collections.new(name)
    scene.collection.children.link(block)
    return block


def mesh_object(name, polygons, materials, into, smooth=True, pass_index=0, uvs=False):
    """A mesh object from meshkit.Polygons, written straight into Blender's arrays; with `uvs`
    also the polygons' texture coordinates as the UV map "UVMap"."""
    vertices, quads, triangles, quad_slots, triangle_slots = polygons.arrays()
    mesh = bpy.data.meshes.new(name)
    mesh.vertices.add(len(vertices))
    mesh.vertices.foreach_set("co", vertices.astype(np.float32).ravel())
    loops = np.concatenate([quads.ravel(), triangles.ravel()]).astype(np.int32)
    mesh.loops.add(len(loops))
    mesh.loops.foreach_set("vertex_index", loops)
    count = len(quads) + len(triangles)
    mesh.polygons.add(count)
    sizes = np.concatenate([np.full(len(quads), 4), np.full(len(triangles), 3)]).astype(np.int32)
    mesh.polygons.foreach_set("loop_start", (np.cumsum(sizes) - sizes).astype(np.int32))
    mesh.polygons.foreach_set("loop_total", sizes)
    mesh.polygons.foreach_set("material_index",
                              np.concatenate([quad_slots, triangle_slots]).astype(np.int32))
    mesh.polygons.foreach_set("use_smooth", np.full(count, smooth, dtype=bool))
    if uvs:
        coordinates = polygons.uvs()
        if coordinates is None:
            raise ValueError(f"mesh {name!r}: no texture coordinates to write")
        layer = mesh.uv_layers.new(name="UVMap")
        layer.data.foreach_set("uv", coordinates[loops].astype(np.float32).ravel())
    mesh.update(calc_edges=True)
    if mesh.validate(verbose=False):
        raise RuntimeError(f"mesh {name!r}: generated geometry was invalid and had to be fixed")
    for material in materials:
        mesh.materials.append(material)
    obj = bpy.data.objects.new(name, mesh)
    obj.pass_index = pass_index
    into.objects.link(obj)
    return obj


def aim(obj, target):
    direction = Vector(target) - obj.location
    obj.rotation_euler = direction.to_track_quat("-Z", "Y").to_euler()


def placed_on(perch, yaw=0.0):
    """The world matrix of an object standing on a plants.Perch: its +Z along the perch
    normal, its +Y along the leaf turned by `yaw` radians about the normal."""
    up = Vector(perch.normal).normalized()
    forward = Vector(perch.forward)
    forward = (forward - up * forward.dot(up)).normalized()
    forward = Matrix.Rotation(yaw, 3, up) @ forward
    side = forward.cross(up)
    rotation = Matrix((side, forward, up)).transposed().to_4x4()
    return Matrix.Translation(Vector(perch.point)) @ rotation


def camera(scene, location, target, lens=50.0, name="Camera"):
    obj = bpy.data.objects.new(name, bpy.data.cameras.new(name))
    obj.location = location
    aim(obj, target)
    obj.data.lens = lens
    obj.data.clip_start = 0.05
    obj.data.clip_end = 500.0
    scene.collection.objects.link(obj)
    scene.camera = obj
    return obj


def sun(scene, direction_to_sun, strength, spectrum, name="Sun", angle_deg=0.53, colour=None):
    """A parallel light: the sun, shining from `direction_to_sun`, with an SPD (e.g. "D65"), or
    with an RGB `colour` when `spectrum` is None (as Cycles sees every light)."""
    import spectral_materials      # imports this module
    obj = bpy.data.objects.new(name, bpy.data.lights.new(name, "SUN"))
    obj.data.energy = strength
    obj.data.angle = math.radians(angle_deg)
    obj.location = Vector(direction_to_sun).normalized() * 20.0
    aim(obj, (0.0, 0.0, 0.0))
    if spectrum is not None:
        spectral_materials.light_spectrum(obj.data, spectrum)
    if colour is not None:
        obj.data.color = colour
    scene.collection.objects.link(obj)
    return obj


def area_light(scene, location, target, energy, size, name="Area", shape="SQUARE", size_y=None,
               colour=(1.0, 1.0, 1.0)):
    """An area light at `location` facing `target` (Blender's lights shine down their -Z)."""
    data = bpy.data.lights.new(name, "AREA")
    data.energy, data.shape, data.size, data.color = energy, shape, size, colour
    if size_y is not None:
        data.size_y = size_y
    obj = bpy.data.objects.new(name, data)
    obj.location = location
    aim(obj, target)
    scene.collection.objects.link(obj)
    return obj


def sky(scene, colour=(0.6, 0.72, 0.95), strength=0.8):
    """A uniform, sky-blue world (Morpho's world is a uniform background that also lights)."""
    world = bpy.data.worlds.new("Sky")
    world.use_nodes = True
    background = world.node_tree.nodes["Background"]
    background.inputs["Color"].default_value = (*colour, 1.0)
    background.inputs["Strength"].default_value = strength
    scene.world = world
    return world


def texture_dir(args):
    """Where a textured scene writes its images (--texture-dir, or beside the output)."""
    folder = args.texture_dir or os.path.join(os.path.dirname(os.path.abspath(args.output)), "textures")
    os.makedirs(folder, exist_ok=True)
    return folder


def _srgb_from_linear(c):
    return np.where(c <= 0.0031308, 12.92 * c, 1.055 * np.power(np.maximum(c, 0.0), 1.0 / 2.4) - 0.055)


def image_file(name, pixels, path, colorspace="sRGB"):
    """Writes `pixels` ((H, W, 3 or 4) float, rows from the bottom) to `path` and returns the
    file loaded as a Blender image, as an artist's texture would be. ".png": 8-bit, linear
    colours encoded as sRGB for colorspace "sRGB", stored as they are for "Non-Color" (normal
    maps); ".exr": 32-bit float, the linear values as they are (an HDR), loaded as "Linear"."""
    height, width, channels = pixels.shape
    rgba = np.concatenate([pixels, np.ones((height, width, 1))], axis=-1) if channels == 3 else pixels
    is_float = path.endswith(".exr")
    stored = np.array(rgba, dtype=np.float64)
    if not is_float and colorspace == "sRGB":
        stored[..., :3] = _srgb_from_linear(np.clip(stored[..., :3], 0.0, 1.0))
    image = bpy.data.images.new(f"{name} (writing)", width, height, alpha=True, float_buffer=is_float)
    if is_float:
        # Blender 3.4 saves a "Linear" float image sRGB-encoded (0.2 -> 0.48, 2000 -> 4.875: the
        # HDR's sun all but gone); a Non-Color one is written as it is, and read back as Linear.
        image.colorspace_settings.name = "Non-Color"
    image.pixels.foreach_set(stored.astype(np.float32).ravel())
    image.filepath_raw = path
    image.file_format = "OPEN_EXR" if is_float else "PNG"
    if is_float:
        image.use_half_precision = False
    image.save()
    bpy.data.images.remove(image)
    loaded = bpy.data.images.load(path, check_existing=False)
    loaded.name = name
    loaded.colorspace_settings.name = "Linear" if is_float else colorspace
    return loaded


def hdr_world(scene, image, strength=1.0, name="HDR sky"):
    """A world lit by an equirectangular HDR image (Environment Texture -> Background), sampled
    by its own map (Cycles' Automatic, 1024 wide) in both renderers."""
    world = bpy.data.worlds.new(name)
    world.use_nodes = True
    tree = world.node_tree
    background = tree.nodes["Background"]
    background.inputs["Strength"].default_value = strength
    environment = tree.nodes.new("ShaderNodeTexEnvironment")
    environment.image = image
    environment.location = (-300, 0)
    tree.links.new(environment.outputs["Color"], background.inputs["Color"])
    scene.world = world
    return world


def render_settings(scene, args, width, height, max_depth=6):
    render = scene.render
    render.engine = "MORPHO"
    render.resolution_x = args.width or width
    render.resolution_y = args.height or height
    render.resolution_percentage = args.resolution_percentage
    render.film_transparent = False
    scene.morpho.samples = args.samples
    scene.morpho.max_depth = max_depth
    scene.view_settings.view_transform = "Standard"    # sky and film colours as rendered
    scene.view_settings.look = "None"
    render.image_settings.file_format = "PNG"


# Global illumination as the GI scenes render it and as Cycles is set to compare (Light Paths:
# 8 bounces of every kind, no clamping; shared/TOOLCHAIN.md "Comparing with Cycles").
GI_BOUNCES = 8


def light_paths(scene, bounces=GI_BOUNCES, integrator="PATH"):
    """Morpho's Light Paths (scene.morpho, Cycles' names): `bounces` of every kind, no clamps."""
    morpho = scene.morpho
    morpho.integrator = integrator
    for name in ("max_bounces", "diffuse_bounces", "glossy_bounces", "transmission_bounces",
                 "transparent_max_bounces"):
        setattr(morpho, name, bounces)
    morpho.sample_clamp_direct = morpho.sample_clamp_indirect = 0.0


def cycles_as_path_tracer(scene, samples, seed=0):
    """Cycles set up as the unbiased NEE + MIS path tracer that Morpho's path integrator is, at
    the scene's Morpho Light Paths (shared/TOOLCHAIN.md, "Comparing with Cycles when light
    bounces"): CPU, light threshold 0, no clamps, Filter Glossy 0, caustics on, no denoising, no
    adaptive sampling, a one-pixel box filter (Morpho's pixel footprint), fixed seed."""
    scene.render.engine = "CYCLES"
    cycles, morpho = scene.cycles, scene.morpho
    cycles.device = "CPU"
    cycles.samples = samples
    cycles.seed = seed
    cycles.use_animated_seed = False
    cycles.use_adaptive_sampling = False
    cycles.use_denoising = False
    cycles.pixel_filter_type = "BOX"
    cycles.filter_width = 1.0
    for name in ("max_bounces", "diffuse_bounces", "glossy_bounces", "transmission_bounces",
                 "transparent_max_bounces", "sample_clamp_direct", "sample_clamp_indirect"):
        setattr(cycles, name, getattr(morpho, name))
    cycles.volume_bounces = 0
    cycles.min_light_bounces = 0          # Russian roulette from bounce 2, as Morpho's
    cycles.light_sampling_threshold = 0.0
    cycles.blur_glossy = 0.0
    cycles.caustics_reflective = cycles.caustics_refractive = True


def evaluated_triangles(scene, objects):
    """Triangles of the objects as the render sees them (modifiers applied)."""
    depsgraph = bpy.context.evaluated_depsgraph_get()
    total = 0
    for obj in objects:
        evaluated = obj.evaluated_get(depsgraph)
        mesh = evaluated.to_mesh()
        mesh.calc_loop_triangles()
        total += len(mesh.loop_triangles)
        evaluated.to_mesh_clear()
    return total


def report_triangles(scene, figure):
    """Prints and returns the evaluated triangle count of each collection of the scene (the
    paper's Table 1 columns: plant, insect) and of the whole scene."""
    counts = {}
    for block in scene.collection.children:
        counts[block.name.lower()] = evaluated_triangles(
            scene, [o for o in block.all_objects if o.type in RENDERED_TYPES])
    counts["total"] = evaluated_triangles(
        scene, [o for o in scene.objects if o.type in RENDERED_TYPES])
    print(f"Morpho scene {figure}: " + ", ".join(f"{k} {v} triangles" for k, v in counts.items()),
          flush=True)
    scene["morpho_triangles"] = counts
    return counts


def run_script(build, description, samples, extra=None, argv=None):
    """A scene script's main: parse its command line, enable Morpho, build(args), save."""
    args = parse_args(script_argv() if argv is None else argv, description, samples, extra)
    enable_morpho()
    build(args)
    save(args.output)
    return args


def save(path):
    for material in bpy.data.materials:
        material.use_fake_user = True      # a material without users is dropped on save
    path = os.path.abspath(path)            # Blender refuses relative paths
    for image in bpy.data.images:
        # Image paths relative to the .blend ('//textures/...'), so that the folder can move.
        if image.filepath_raw and not image.filepath_raw.startswith("//"):
            image.filepath_raw = "//" + os.path.relpath(image.filepath_raw, os.path.dirname(path))
    bpy.ops.wm.save_as_mainfile(filepath=path, check_existing=False)
    print(f"Morpho scene written to {path}", flush=True)
