"""Helpers for scripts that run INSIDE Blender (blender -b --python ...): build scenes without
bpy.ops (no context needed), enable the add-on, render, read images back, write results."""

import hashlib
import json
import math
import pathlib
import sys

import addon_utils
import bmesh
import bpy
import numpy as np
from mathutils import Vector


def script_args():
    """Arguments after Blender's `--`."""
    return sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []


def registered_engines():
    return {e.bl_idname for e in bpy.types.RenderEngine.__subclasses__() if e.is_registered}


def enable_morpho():
    """Enables the add-on found through BLENDER_USER_SCRIPTS; raises if it does not register."""
    module = addon_utils.enable("morpho", default_set=True, handle_error=None)
    if module is None or "MORPHO" not in registered_engines():
        raise RuntimeError("the Morpho add-on did not register (is BLENDER_USER_SCRIPTS set?)")
    return module


def new_scene(name, width=64, height=48, engine="MORPHO"):
    return configure_scene(bpy.data.scenes.new(name), width, height, engine)


def reset_startup_scene(width=64, height=48, engine="MORPHO"):
    """The startup scene emptied of its cube, light and camera (for .blend files to save)."""
    scene = bpy.context.scene
    for obj in list(scene.objects):
        bpy.data.objects.remove(obj)
    return configure_scene(scene, width, height, engine)


def configure_scene(scene, width, height, engine):
    scene.render.engine = engine
    scene.render.resolution_x = width
    scene.render.resolution_y = height
    scene.render.resolution_percentage = 100
    scene.render.film_transparent = False
    scene.view_settings.view_transform = "Standard"
    scene.view_settings.look = "None"
    scene.render.dither_intensity = 0.0
    scene.world = None
    return scene


def link(scene, obj):
    scene.collection.objects.link(obj)
    return obj


def look_at(obj, target):
    direction = Vector(target) - obj.location
    obj.rotation_euler = direction.to_track_quat("-Z", "Y").to_euler()


def add_camera(scene, location=(0.0, -6.0, 3.0), target=(0.0, 0.0, 0.5), name="Camera", **params):
    data = bpy.data.cameras.new(name)
    for key, value in params.items():
        setattr(data, key, value)
    obj = link(scene, bpy.data.objects.new(name, data))
    obj.location = location
    look_at(obj, target)
    scene.camera = obj
    return obj


def mesh_from_bmesh(name, build):
    bm = bmesh.new()
    bm.loops.layers.uv.new("UVMap")  # the primitives' calc_uvs writes into it
    build(bm)
    mesh = bpy.data.meshes.new(name)
    bm.to_mesh(mesh)
    bm.free()
    return mesh


def cube_mesh(name="Cube", size=2.0):
    return mesh_from_bmesh(name, lambda bm: bmesh.ops.create_cube(bm, size=size, calc_uvs=True))


def sphere_mesh(name="Sphere", radius=1.0, segments=32, rings=16, smooth=True):
    def build(bm):
        bmesh.ops.create_uvsphere(bm, u_segments=segments, v_segments=rings, radius=radius,
                                  calc_uvs=True)
        for face in bm.faces:
            face.smooth = smooth
    return mesh_from_bmesh(name, build)


def plane_mesh(name="Plane", size=2.0):
    return mesh_from_bmesh(name, lambda bm: bmesh.ops.create_grid(
        bm, x_segments=1, y_segments=1, size=size / 2.0, calc_uvs=True))


def add_object(scene, name, mesh, location=(0.0, 0.0, 0.0), material=None):
    obj = link(scene, bpy.data.objects.new(name, mesh))
    obj.location = location
    if material is not None:
        obj.data.materials.clear()
        obj.data.materials.append(material)
    return obj


def diffuse_material(name, color=(0.8, 0.8, 0.8)):
    """A material whose surface is one Diffuse BSDF (Lambertian, roughness 0)."""
    material = bpy.data.materials.new(name)
    material.use_nodes = True
    tree = material.node_tree
    tree.nodes.clear()
    output = tree.nodes.new("ShaderNodeOutputMaterial")
    diffuse = tree.nodes.new("ShaderNodeBsdfDiffuse")
    diffuse.inputs["Color"].default_value = (*color, 1.0)
    diffuse.inputs["Roughness"].default_value = 0.0
    tree.links.new(diffuse.outputs["BSDF"], output.inputs["Surface"])
    material.use_fake_user = True
    return material


def emission_material(name, strength=1.0, color=(1.0, 1.0, 1.0)):
    """A material whose surface is one Emission shader."""
    material = bpy.data.materials.new(name)
    material.use_nodes = True
    tree = material.node_tree
    tree.nodes.clear()
    emission = tree.nodes.new("ShaderNodeEmission")
    emission.inputs["Color"].default_value = (*color, 1.0)
    emission.inputs["Strength"].default_value = strength
    tree.links.new(emission.outputs["Emission"], tree.nodes.new("ShaderNodeOutputMaterial").inputs["Surface"])
    material.use_fake_user = True
    return material


def add_light(scene, light_type, location, target=(0.0, 0.0, 0.0), name=None, **params):
    data = bpy.data.lights.new(name or light_type.title(), light_type)
    for key, value in params.items():
        setattr(data, key, value)
    obj = link(scene, bpy.data.objects.new(data.name, data))
    obj.location = location
    look_at(obj, target)
    return obj


def world_color(scene, color, strength=1.0):
    world = bpy.data.worlds.new(f"{scene.name}World")
    world.use_nodes = True
    background = world.node_tree.nodes["Background"]
    background.inputs["Color"].default_value = (*color, 1.0)
    background.inputs["Strength"].default_value = strength
    scene.world = world
    return world


def configure_cycles(scene, samples=64, max_bounces=0, seed=0):
    """Cycles on the CPU for reference renders: direct light only, no denoiser (Debian's Cycles
    has no OpenImageDenoise), a box pixel filter of one pixel as Morpho's film."""
    scene.render.engine = "CYCLES"
    cycles = scene.cycles
    cycles.device = "CPU"
    cycles.samples = samples
    cycles.use_adaptive_sampling = False
    cycles.use_denoising = False
    cycles.max_bounces = max_bounces
    cycles.seed = seed
    cycles.pixel_filter_type = "BOX"
    cycles.filter_width = 1.0
    cycles.sample_clamp_direct = 0.0
    cycles.sample_clamp_indirect = 0.0


def render_exr(scene, path, file_format="OPEN_EXR"):
    """Renders `scene` with its engine to a float EXR (file_format "OPEN_EXR_MULTILAYER": with
    the view layer's passes); returns the error text or None."""
    scene.render.filepath = path
    settings = scene.render.image_settings
    settings.file_format = file_format
    settings.color_depth = "32"
    settings.exr_codec = "ZIP"
    try:
        bpy.ops.render.render(write_still=True, scene=scene.name)
    except RuntimeError as error:
        return str(error)
    return None


def render_with_engines(scene, out_dir, prefix, engines):
    """The parity kit's render step: for each (engine name, configure(scene)) renders `scene` to
    <out_dir>/<prefix><engine>.exr and saves its pixels as <prefix><engine>.npy (row 0 = top).
    Returns {engine: error text} for the renders that failed."""
    errors = {}
    for engine, configure in engines.items():
        configure(scene)
        path = str(pathlib.Path(out_dir) / f"{prefix}{engine}.exr")
        print(f"@@render {prefix}{engine}", flush=True)
        error = render_exr(scene, path)
        if error:
            errors[engine] = error
        else:
            np.save(str(pathlib.Path(out_dir) / f"{prefix}{engine}.npy"), load_pixels(path))
    return errors


def render_only(scene):
    """Renders `scene` without saving (for frames too large to write quickly); returns the
    error text or None."""
    try:
        bpy.ops.render.render(write_still=False, scene=scene.name)
    except RuntimeError as error:
        return str(error)
    return None


def load_pixels(path):
    """(H, W, 4) float32 linear pixels of an image file, row 0 = top."""
    image = bpy.data.images.load(path, check_existing=False)
    try:
        width, height = image.size
        pixels = np.empty(width * height * 4, dtype=np.float32)
        image.pixels.foreach_get(pixels)
    finally:
        bpy.data.images.remove(image)
    return pixels.reshape(height, width, 4)[::-1]


def _plain(value):
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, (np.floating, np.integer)):
        return value.item()
    if isinstance(value, float) and not math.isfinite(value):
        return repr(value)
    raise TypeError(f"not serialisable: {type(value)}")


def write_json(path, data):
    with open(path, "w") as stream:
        json.dump(data, stream, default=_plain, indent=1)


def cache_key(case, spec, script, scene_dir):
    """The key of a Cycles render kept across test runs: the case, its settings and Blender's
    version, and every script the render depends on (the scene scripts in scene_dir, the case
    script, this kit)."""
    digest = hashlib.sha256()
    for path in sorted(pathlib.Path(scene_dir).glob("*.py")) + [pathlib.Path(script), pathlib.Path(__file__)]:
        digest.update(path.read_bytes())
    digest.update(json.dumps([case, spec, bpy.app.version_string]).encode())
    return f"{case}_{digest.hexdigest()[:16]}"


def run_cached_cases(run_case, names):
    """The main() of a case script run as `-- <out_dir> <cache_dir> [case ...]`: runs
    run_case(case, out, cache) for the cases named (all by default) into <out_dir>/results.json."""
    args = script_args()
    out, cache = pathlib.Path(args[0]), pathlib.Path(args[1])
    cache.mkdir(parents=True, exist_ok=True)
    enable_morpho()
    write_json(out / "results.json", {case: run_case(case, out, cache) for case in (args[2:] or list(names))})
