"""Inside Blender: renders the same scenes with Cycles (CPU, direct light only, no denoiser, box
filter) and with Morpho, and saves both images as <out>/<case>_cycles.npy and
<out>/<case>_morpho.npy (row 0 = top). results.json lists the cases and any render error.

Light cases: Lambertian objects under one light each (sun, point, spot, the four area shapes).
Silhouette cases: transparent film, no lights; the alpha channels are the object masks, for
perspective and orthographic cameras, every sensor fit, shift and clipping.

Usage: blender -b --factory-startup --python parity_cases.py -- <out_dir> [case ...]
"""

import math
import os
import sys

import bpy
import numpy as np

sys.path.insert(0, os.path.dirname(__file__))
sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "..", "blend_scenes"))
import kit  # noqa: E402
import scene_kit  # noqa: E402
import sky_model  # noqa: E402

LIGHT_SIZE = (96, 64)
CYCLES_LIGHT_SAMPLES = 512
MORPHO_LIGHT_SAMPLES = 64
SILHOUETTE_SAMPLES = 64


def diffuse_set(scene, ground=True):
    """A ground, a cube and a finely tessellated smooth sphere, all Lambertian."""
    if ground:
        grey = kit.diffuse_material("ParityGrey", (0.8, 0.8, 0.8))
        kit.add_object(scene, "Ground", kit.plane_mesh("ParityGround", 30.0), material=grey)
    cube = kit.add_object(scene, "Cube", kit.cube_mesh("ParityCube", 1.2), (-1.0, 0.3, 0.6),
                          material=kit.diffuse_material("ParityBlue", (0.2, 0.4, 0.8)))
    cube.rotation_euler = (0.0, 0.0, math.radians(30))
    kit.add_object(scene, "Sphere", kit.sphere_mesh("ParitySphere", 0.7, 96, 48), (1.0, -0.2, 0.7),
                   material=kit.diffuse_material("ParityOrange", (0.8, 0.4, 0.1)))
    kit.add_camera(scene, (0.0, -6.5, 4.0), (0.0, 0.0, 0.4))


def textured_diffuse(name, build_color):
    """A Diffuse BSDF whose Color comes from a node tree (per-hit base colour)."""
    material = kit.diffuse_material(name)
    tree = material.node_tree
    diffuse = tree.nodes["Diffuse BSDF"]
    tree.links.new(build_color(tree), diffuse.inputs["Color"])
    return material


def _checker(tree):
    checker = tree.nodes.new("ShaderNodeTexChecker")
    checker.inputs["Scale"].default_value = 6.0
    checker.inputs["Color1"].default_value = (0.85, 0.8, 0.7, 1.0)
    checker.inputs["Color2"].default_value = (0.15, 0.3, 0.2, 1.0)
    return checker.outputs["Color"]


def _noise_ramp(tree):
    noise = tree.nodes.new("ShaderNodeTexNoise")
    noise.inputs["Scale"].default_value = 4.0
    ramp = tree.nodes.new("ShaderNodeValToRGB")
    ramp.color_ramp.elements[0].color = (0.9, 0.3, 0.05, 1.0)
    ramp.color_ramp.elements[1].color = (0.1, 0.2, 0.9, 1.0)
    tree.links.new(noise.outputs["Fac"], ramp.inputs["Fac"])
    return ramp.outputs["Color"]


def _voronoi(tree):
    voronoi = tree.nodes.new("ShaderNodeTexVoronoi")
    voronoi.inputs["Scale"].default_value = 3.0
    return voronoi.outputs["Color"]


def textured_set(scene):
    """diffuse_set with textured colours: a checker ground, a Voronoi cube, a Noise -> Color
    Ramp sphere, under a sun."""
    diffuse_set(scene)
    for obj, build in (("Ground", _checker), ("Cube", _voronoi), ("Sphere", _noise_ramp)):
        target = next(o for o in scene.objects if o.name.split(".")[0] == obj)  # names repeat across scenes
        target.data.materials[0] = textured_diffuse(f"Parity{obj}Textured", build)
    kit.add_light(scene, "SUN", (3.0, -2.0, 5.0), energy=3.0, angle=math.radians(3.0))


def alpha_card_material(name):
    """Principled BSDF whose Alpha is a Checker's Fac (per-hit cut-outs, as a leaf texture)."""
    material = bpy.data.materials.new(name)
    material.use_nodes = True
    tree = material.node_tree
    principled = tree.nodes["Principled BSDF"]
    principled.inputs["Base Color"].default_value = (0.2, 0.7, 0.2, 1.0)
    principled.inputs["Specular"].default_value = 0.0
    checker = tree.nodes.new("ShaderNodeTexChecker")
    checker.inputs["Scale"].default_value = 4.0
    tree.links.new(checker.outputs["Fac"], principled.inputs["Alpha"])
    material.use_fake_user = True
    return material


def alpha_set(scene):
    """diffuse_set with a checker-cut card between the sun and the objects: its shadow and the
    view through it pass the cut-outs (transparent bounces, transparent shadows)."""
    diffuse_set(scene)
    card = kit.add_object(scene, "Card", kit.plane_mesh("ParityCard", 3.0), (0.0, -0.6, 2.2),
                          material=alpha_card_material("ParityAlphaCard"))
    card.rotation_euler = (math.radians(20), 0.0, 0.0)
    kit.add_light(scene, "SUN", (3.0, -2.0, 5.0), energy=3.0, angle=math.radians(3.0))


HDR_SUN = np.array([0.4, -0.5, 0.77]) / np.linalg.norm([0.4, -0.5, 0.77])
HDR_SUN_RADIUS_DEG, HDR_SUN_RADIANCE = 4.0, 2000.0


def hdr_pixels(width=256, height=128, sun=True):
    """(height, width, 3) radiance, rows from the bottom: a sky gradient and (sun) a 4-degree disc
    of radiance 2000 towards HDR_SUN, with Blender's equirectangular directions (sky_model.py's,
    measured in Cycles: +X at the image's centre, +Y at u = 1/4); and the disc's irradiance at
    normal incidence, the sum of radiance x solid angle x cosine over its pixels."""
    d = sky_model.directions(width, height)
    sky = 0.2 + 0.6 * np.clip(d[..., 2], 0, 1)[..., None] * np.array([0.5, 0.7, 1.0])
    disc = d @ HDR_SUN > np.cos(np.radians(HDR_SUN_RADIUS_DEG))
    irradiance = float((HDR_SUN_RADIANCE * (d @ HDR_SUN) * disc * sky_model.pixel_solid_angles(width, height)).sum())
    return (np.where(disc[..., None], HDR_SUN_RADIANCE, sky) if sun else sky), irradiance


def hdr_world(scene, out_dir, sun=True, mirrored=False):
    """An equirectangular HDR made here (no downloaded asset): hdr_pixels saved as EXR and read by
    an Environment Texture (mirrored: its columns reversed, what a lookup mirrored in u reads).
    Returns the sun disc's irradiance."""
    rgb, irradiance = hdr_pixels(sun=sun)
    if mirrored:
        rgb = np.ascontiguousarray(rgb[:, ::-1])
    height, width = rgb.shape[:2]
    name = ("ParityHDR" if sun else "ParityHDRSky") + ("Mirrored" if mirrored else "")
    image = bpy.data.images.new(name, width, height, alpha=True, float_buffer=True)
    # Blender 3.4 saves a "Linear" float image sRGB-encoded (0.2 -> 0.48, 2000 -> 4.9: the sun was
    # all but missing); a Non-Color one is written as it is, then read back as Linear.
    image.colorspace_settings.name = "Non-Color"
    image.pixels.foreach_set(np.concatenate([rgb, np.ones((height, width, 1))], axis=-1).astype(np.float32).ravel())
    path = os.path.join(out_dir, f"{name.lower()}.exr")
    image.filepath_raw = path
    image.file_format = "OPEN_EXR"
    image.use_half_precision = False
    image.save()
    image = bpy.data.images.load(path)
    image.colorspace_settings.name = "Linear"
    world = kit.world_color(scene, (1.0, 1.0, 1.0), 1.0)
    env = world.node_tree.nodes.new("ShaderNodeTexEnvironment")
    env.image = image
    world.node_tree.links.new(env.outputs["Color"], world.node_tree.nodes["Background"].inputs["Color"])
    return irradiance


def hdr_sky_and_sun_lamp(scene, out_dir):
    """hdr_world's sky without its disc, and a Blender sun lamp where the docstring puts the disc
    (angle = the disc's diameter, strength = its irradiance): in Cycles this must light the scene
    as hdr_world does, which pins the HDR's sun to the direction its docstring gives."""
    irradiance = hdr_world(scene, out_dir, sun=False)
    kit.add_light(scene, "SUN", tuple(HDR_SUN * 10.0), energy=irradiance, angle=math.radians(2 * HDR_SUN_RADIUS_DEG))


def principled_material(name, color, **inputs):
    """A Principled BSDF with the given base colour and inputs (Blender's names, "Sheen_Tint"
    for "Sheen Tint")."""
    material = bpy.data.materials.new(name)
    material.use_nodes = True
    principled = material.node_tree.nodes["Principled BSDF"]
    principled.inputs["Base Color"].default_value = (*color, 1.0)
    for key, value in inputs.items():
        principled.inputs[key.replace("_", " ")].default_value = value
    material.use_fake_user = True
    return material


def principled_set(scene, label, **inputs):
    """diffuse_set with every object's material a Principled BSDF of the same colour."""
    diffuse_set(scene)
    colors = {"Ground": (0.8, 0.8, 0.8), "Cube": (0.2, 0.4, 0.8), "Sphere": (0.8, 0.4, 0.1)}
    for obj, color in colors.items():
        target = next(o for o in scene.objects if o.name.split(".")[0] == obj)
        target.data.materials[0] = principled_material(f"Parity{obj}{label}", color, **inputs)


def _sun(scene):
    kit.add_light(scene, "SUN", (3.0, -2.0, 5.0), energy=3.0, angle=math.radians(3.0))


def _noise_bump(tree, strength=0.6):
    """A Bump of a Noise texture (both renderers evaluate Blender's noise)."""
    noise = tree.nodes.new("ShaderNodeTexNoise")
    noise.inputs["Scale"].default_value = 6.0
    bump = tree.nodes.new("ShaderNodeBump")
    bump.inputs["Strength"].default_value = strength
    bump.inputs["Distance"].default_value = 0.05
    tree.links.new(noise.outputs["Fac"], bump.inputs["Height"])
    return bump.outputs["Normal"]


def clearcoat_normal_set(scene, coat_normal):
    """Principled with a clearcoat over a bumped base: the Normal input bends the base lobes while
    the coat keeps the smooth normal (coat_normal False) or takes its own bump (True)."""
    principled_set(scene, "CoatN" if coat_normal else "CoatB", Specular=0.5, Roughness=0.45, Clearcoat=1.0,
                   Clearcoat_Roughness=0.15)
    for material in {o.data.materials[0] for o in scene.objects if o.type == "MESH"}:
        tree = material.node_tree
        principled = tree.nodes["Principled BSDF"]
        tree.links.new(_noise_bump(tree), principled.inputs["Clearcoat Normal" if coat_normal else "Normal"])
    _sun(scene)


def write_png(name, pixels, colorspace):
    """An 8-bit RGBA PNG written beside the renders; the image is file-backed from then on (OIIO
    reads the file for Morpho), pixels (H, W, 4) in [0, 1], row 0 = bottom as Blender's. (Not
    removed and loaded again: a removed image's datablock may still be referenced.)"""
    height, width = pixels.shape[:2]
    image = bpy.data.images.new(name, width, height, alpha=True)
    image.pixels.foreach_set(pixels.astype(np.float32).ravel())
    image.filepath_raw = os.path.join(OUT_DIR, f"{name}.png")
    image.file_format = "PNG"
    image.save()
    image.colorspace_settings.name = colorspace
    return image


def image_texture_set(scene):
    """diffuse_set whose colours are one Image Texture (a PNG written here, sRGB, Linear
    interpolation), tiled 6 x 6 on the ground by a Mapping node, under a sun."""
    diffuse_set(scene)
    rng = np.random.default_rng(11)
    pixels = np.ones((16, 16, 4))
    pixels[..., :3] = rng.uniform(0.05, 0.95, (16, 16, 3))
    image = write_png("parity_albedo", pixels, "sRGB")
    for obj in ("Ground", "Cube", "Sphere"):
        target = next(o for o in scene.objects if o.name.split(".")[0] == obj)
        material = kit.diffuse_material(f"Parity{obj}Image")
        tree = material.node_tree
        texture = tree.nodes.new("ShaderNodeTexImage")
        texture.image = image
        if obj == "Ground":
            mapping = tree.nodes.new("ShaderNodeMapping")
            mapping.inputs["Scale"].default_value = (6.0, 6.0, 1.0)
            tree.links.new(tree.nodes.new("ShaderNodeTexCoord").outputs["UV"], mapping.inputs["Vector"])
            tree.links.new(mapping.outputs["Vector"], texture.inputs["Vector"])
        tree.links.new(texture.outputs["Color"], tree.nodes["Diffuse BSDF"].inputs["Color"])
        target.data.materials[0] = material
    _sun(scene)


def normal_map_set(scene):
    """diffuse_set with a tangent-space Normal Map (a Non-Color PNG of ripples written here) on
    every object's Diffuse BSDF, the sun low so the bent normals show."""
    diffuse_set(scene)
    # Texels larger than the pixels everywhere (16 over the whole ground, 8 per ripple): both
    # renderers interpolate the normals bilinearly. Where a pixel covers many texels Morpho
    # filters the normal map (mip-mapped lookups) and Cycles averages shading over point samples,
    # which differ for a normal map (shading is not linear in the normal).
    size = 16
    y, x = np.meshgrid((np.arange(size) + 0.5) / size, (np.arange(size) + 0.5) / size, indexing="ij")
    # Ripples of slope 0.5 in x and 0.35 in y: n = normalize(-dh/dx, -dh/dy, 1), encoded n * 0.5 + 0.5.
    dx, dy = 0.5 * np.cos(2 * np.pi * 2 * x), 0.35 * np.sin(2 * np.pi * 2 * y)
    n = np.stack([-dx, -dy, np.ones_like(x)], axis=-1)
    n /= np.linalg.norm(n, axis=-1, keepdims=True)
    image = write_png("parity_normal", np.concatenate([n * 0.5 + 0.5, np.ones((size, size, 1))], axis=-1), "Non-Color")
    for obj, color in (("Ground", (0.8, 0.8, 0.8)), ("Cube", (0.2, 0.4, 0.8)), ("Sphere", (0.8, 0.4, 0.1))):
        target = next(o for o in scene.objects if o.name.split(".")[0] == obj)
        material = kit.diffuse_material(f"Parity{obj}NormalMap", color)
        tree = material.node_tree
        texture = tree.nodes.new("ShaderNodeTexImage")
        texture.image = image
        normal_map = tree.nodes.new("ShaderNodeNormalMap")
        normal_map.space = "TANGENT"
        tree.links.new(texture.outputs["Color"], normal_map.inputs["Color"])
        tree.links.new(normal_map.outputs["Normal"], tree.nodes["Diffuse BSDF"].inputs["Normal"])
        target.data.materials[0] = material
    kit.add_light(scene, "SUN", (4.0, -1.0, 1.6), energy=3.0, angle=math.radians(3.0))


def rough_transmission_set(scene):
    """A rough Principled glass sphere and cube (Transmission 1, Roughness 0.15, Transmission
    Roughness 0.4) on the grey ground under a warm uniform world: seen through, the ground and
    the world blur. At 2 bounces (BOUNCE_CASES): in, out, and the world or the ground's emission-free
    light beyond, so the lobe itself is compared, not light trapped by total internal reflection."""
    diffuse_set(scene)
    for obj, color in (("Cube", (0.7, 0.85, 1.0)), ("Sphere", (1.0, 0.9, 0.7))):
        target = next(o for o in scene.objects if o.name.split(".")[0] == obj)
        target.location.z += 0.1  # no face coplanar with the ground (rays leaving through it)
        target.data.materials[0] = principled_material(f"Parity{obj}RoughGlass", color, Transmission=1.0,
                                                       Roughness=0.15, Transmission_Roughness=0.4, IOR=1.45)
    kit.world_color(scene, (0.8, 0.7, 0.6), 1.2)


def tinted_glass_set(rough):
    """Principled glass with Specular Tint 1 and a saturated Base Color (Cycles 3.4: its reflection
    closure has cspec0 = lerp(1, base colour, Specular Tint), Fresnel-blended per microfacet), smooth
    or rough, on a dark ground under a bright uniform world: the world's reflection is a large share
    of the glass's blue and green, which the orange tint nearly removes. 2 bounces, as
    rough_transmission_set."""
    return lambda scene: _tinted_glass(scene, rough)


def _tinted_glass(scene, rough):
    diffuse_set(scene)
    ground = next(o for o in scene.objects if o.name.split(".")[0] == "Ground")
    ground.data.materials[0] = kit.diffuse_material("ParityDarkGrey", (0.1, 0.1, 0.1))
    roughness = {"Roughness": 0.2, "Transmission_Roughness": 0.3} if rough else {"Roughness": 0.0}
    for obj, color in (("Cube", (0.9, 0.35, 0.05)), ("Sphere", (0.1, 0.5, 0.9))):
        target = next(o for o in scene.objects if o.name.split(".")[0] == obj)
        target.location.z += 0.1  # no face coplanar with the ground
        target.data.materials[0] = principled_material(f"Parity{obj}TintGlass{int(rough)}", color, Transmission=1.0,
                                                       Specular_Tint=1.0, IOR=1.5, **roughness)
    kit.world_color(scene, (1.0, 1.0, 1.0), 1.0)


def light_case(light_type, location, target=(0.0, 0.0, 0.0), **params):
    def build(scene):
        diffuse_set(scene)
        kit.add_light(scene, light_type, location, target, **params)
    return build


LIGHT_CASES = {
    "sun": light_case("SUN", (3.0, -2.0, 5.0), energy=3.0, angle=math.radians(3.0)),
    "point": light_case("POINT", (2.0, -2.5, 3.5), energy=600.0, shadow_soft_size=0.2),
    "spot": light_case("SPOT", (-1.5, -3.0, 4.0), (0.3, 0.0, 0.0), energy=1500.0,
                       spot_size=math.radians(35), spot_blend=0.3, shadow_soft_size=0.1),
    "area_square": light_case("AREA", (1.0, -2.0, 3.0), energy=400.0, shape="SQUARE", size=1.5),
    "area_rectangle": light_case("AREA", (-1.0, -2.0, 3.0), energy=400.0, shape="RECTANGLE",
                                 size=2.5, size_y=0.6),
    "area_disk": light_case("AREA", (0.5, -1.5, 2.5), energy=300.0, shape="DISK", size=1.2),
    "area_ellipse": light_case("AREA", (0.0, -2.5, 3.5), (0.5, 0.0, 0.0), energy=500.0,
                               shape="ELLIPSE", size=2.0, size_y=0.8),
    "world": lambda scene: (diffuse_set(scene), kit.world_color(scene, (0.6, 0.5, 0.4), 1.5)),
    "sun_textured": textured_set,
    "sun_alpha": alpha_set,
    "hdr_world": lambda scene: (diffuse_set(scene), hdr_world(scene, OUT_DIR)),
    # The Principled BSDF's lobes (Cycles 3.4's): Burley diffuse at full roughness (its
    # retro-reflection), a GTR1 clearcoat under the sun, sheen with tint under a uniform world
    # (the rims).
    "sun_principled_diffuse": lambda scene: (
        principled_set(scene, "Burley", Specular=0.0, Roughness=1.0),
        kit.add_light(scene, "SUN", (3.0, -2.0, 5.0), energy=3.0, angle=math.radians(3.0))),
    "sun_principled_clearcoat": lambda scene: (
        principled_set(scene, "Coat", Specular=0.0, Roughness=0.5, Clearcoat=1.0, Clearcoat_Roughness=0.3),
        kit.add_light(scene, "SUN", (3.0, -2.0, 5.0), energy=3.0, angle=math.radians(3.0))),
    "world_principled_sheen": lambda scene: (
        principled_set(scene, "Sheen", Specular=0.0, Roughness=0.5, Sheen=1.0, Sheen_Tint=0.5),
        kit.world_color(scene, (0.6, 0.5, 0.4), 1.5)),
    # The Principled specular as Cycles 3.4's: cspec0 with Specular Tint (its luminance
    # approximation) and the renormalised dielectric Fresnel, partly metallic, under a sun and a world.
    "sun_principled_specular": lambda scene: (
        principled_set(scene, "Spec", Specular=1.0, Specular_Tint=0.7, Roughness=0.35, Metallic=0.3),
        _sun(scene), kit.world_color(scene, (0.3, 0.3, 0.35), 1.0)),
    # Anisotropic GGX along Cycles' default radial tangent, rotated; metallic so the lobe shows.
    "sun_principled_anisotropic": lambda scene: (
        principled_set(scene, "Aniso", Metallic=1.0, Roughness=0.35, Anisotropic=0.8, Anisotropic_Rotation=0.15),
        _sun(scene), kit.world_color(scene, (0.3, 0.3, 0.35), 1.0)),
    "sun_clearcoat_smooth_over_bump": lambda scene: clearcoat_normal_set(scene, False),
    "sun_clearcoat_normal": lambda scene: clearcoat_normal_set(scene, True),
    "sun_image_png": image_texture_set,
    "sun_normal_map": normal_map_set,
}
def _isotropic(scene):
    for material in {o.data.materials[0] for o in scene.objects if o.type == "MESH"}:
        material.node_tree.nodes["Principled BSDF"].inputs["Anisotropic"].default_value = 0.0


def _untinted(scene):
    for material in {o.data.materials[0] for o in scene.objects if o.type == "MESH"}:
        principled = material.node_tree.nodes.get("Principled BSDF")
        if principled is not None:
            principled.inputs["Specular Tint"].default_value = 0.0


# Cases Morpho renders once more with the feature they test switched off (<case>_off_morpho.npy):
# the test checks that Cycles' picture tells the two apart.
SENSITIVITY = {"sun_principled_anisotropic": _isotropic, "hdr_world": lambda scene: hdr_world(scene, OUT_DIR, mirrored=True), "world_tinted_glass_smooth": _untinted,
               "world_tinted_glass_rough": _untinted}
# Cases rendered with light bounces (Morpho's path integrator and Cycles as a plain NEE + MIS path
# tracer at the same bounces): case -> (build, bounces, Morpho samples).
BOUNCE_CASES = {
    "world_rough_transmission": (rough_transmission_set, 2, 256),
    "world_tinted_glass_smooth": (tinted_glass_set(False), 2, 256),
    "world_tinted_glass_rough": (tinted_glass_set(True), 2, 256),
}
# Cycles alone: references the tests compare Cycles' own cases with (case -> build).
CYCLES_ONLY_CASES = {"hdr_sky_sun_lamp": lambda scene: (diffuse_set(scene), hdr_sky_and_sun_lamp(scene, OUT_DIR))}
OUT_DIR = None  # main() sets it: scenes that write files (the HDR) put them beside the renders


def silhouette_case(size, **camera):
    def build(scene):
        diffuse_set(scene, ground=False)   # masks of the objects only
        data = scene.camera.data
        for key, value in camera.items():
            setattr(data, key, value)
        scene.render.resolution_x, scene.render.resolution_y = size
        scene.render.film_transparent = True
    return build


WIDE, TALL = (160, 112), (112, 160)
SILHOUETTE_CASES = {
    "persp_auto_wide": silhouette_case(WIDE, sensor_fit="AUTO"),
    "persp_auto_tall": silhouette_case(TALL, sensor_fit="AUTO"),
    "persp_horizontal_tall": silhouette_case(TALL, sensor_fit="HORIZONTAL", lens=65.0),
    "persp_vertical_wide": silhouette_case(WIDE, sensor_fit="VERTICAL", sensor_height=30.0),
    "persp_shift": silhouette_case(WIDE, shift_x=0.12, shift_y=-0.08, lens=45.0),
    "persp_clipped": silhouette_case(WIDE, clip_start=6.6, clip_end=7.3),
    "ortho_auto_wide": silhouette_case(WIDE, type="ORTHO", ortho_scale=5.5),
    "ortho_vertical_tall": silhouette_case(TALL, type="ORTHO", ortho_scale=5.0, sensor_fit="VERTICAL"),
    "ortho_horizontal_shift": silhouette_case(WIDE, type="ORTHO", ortho_scale=6.0,
                                              sensor_fit="HORIZONTAL", shift_x=-0.1, shift_y=0.15),
}


def render_both(name, scene, out_dir, cycles_samples, morpho_samples, bounces=0):
    if bounces:
        scene_kit.light_paths(scene, bounces)  # Morpho's Light Paths, which Cycles copies

    def cycles(scene):
        if bounces:
            scene_kit.cycles_as_path_tracer(scene, cycles_samples)
        else:
            kit.configure_cycles(scene, samples=cycles_samples, max_bounces=0)
            scene.cycles.light_sampling_threshold = 0.0

    def morpho(scene):
        scene.render.engine = "MORPHO"
        scene.morpho.samples = morpho_samples
        if not bounces:
            scene.morpho.max_depth = 0
            scene.morpho.max_bounces = 0  # the path integrator at Cycles' bounces 0: direct light
    return kit.render_with_engines(scene, out_dir, f"{name}_", {"cycles": cycles, "morpho": morpho})


def render_sensitivity(name, scene, out_dir, results):
    """Morpho once more with the case's feature off (SENSITIVITY), as <name>_off_morpho.npy."""
    if name in SENSITIVITY:
        SENSITIVITY[name](scene)
        results[name]["errors"].update(kit.render_with_engines(
            scene, out_dir, f"{name}_off_", {"morpho": lambda scene: None}))


def main():
    args = kit.script_args()
    out_dir, names = args[0], set(args[1:])
    global OUT_DIR
    OUT_DIR = out_dir
    kit.enable_morpho()
    results = {}
    for cases, size, cycles_samples, morpho_samples in (
            (LIGHT_CASES, LIGHT_SIZE, CYCLES_LIGHT_SAMPLES, MORPHO_LIGHT_SAMPLES),
            (SILHOUETTE_CASES, WIDE, SILHOUETTE_SAMPLES, SILHOUETTE_SAMPLES)):
        for name, build in cases.items():
            if names and name not in names:
                continue
            scene = kit.new_scene(name, *size)
            build(scene)
            results[name] = {"errors": render_both(name, scene, out_dir, cycles_samples,
                                                   morpho_samples)}
            render_sensitivity(name, scene, out_dir, results)
    for name, build in CYCLES_ONLY_CASES.items():
        if names and name not in names:
            continue
        scene = kit.new_scene(name, *LIGHT_SIZE)
        build(scene)
        results[name] = {"errors": kit.render_with_engines(scene, out_dir, f"{name}_", {"cycles": lambda scene: (
            kit.configure_cycles(scene, samples=CYCLES_LIGHT_SAMPLES, max_bounces=0),
            setattr(scene.cycles, "light_sampling_threshold", 0.0))})}
    for name, (build, bounces, morpho_samples) in BOUNCE_CASES.items():
        if names and name not in names:
            continue
        scene = kit.new_scene(name, *LIGHT_SIZE)
        build(scene)
        results[name] = {"errors": render_both(name, scene, out_dir, CYCLES_LIGHT_SAMPLES, morpho_samples, bounces)}
        render_sensitivity(name, scene, out_dir, results)
    kit.write_json(os.path.join(out_dir, "results.json"), results)


main()
