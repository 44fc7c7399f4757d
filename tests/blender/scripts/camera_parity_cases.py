"""Inside Blender: camera and time cases rendered with Cycles (CPU, bounces 0, no denoiser, box
filter) and with Morpho's path integrator (max bounces 0) at the same sample count, saved as
<out>/<case>_cycles.npy and <out>/<case>_morpho.npy (row 0 = top); results.json lists the
cases, their render errors and the wall time of each render.

Depth of field: small bright emissive spheres strewn in depth in front of and behind a lit
sphere (their bokeh), round and 5-blade anamorphic apertures, a focus object, an orthographic
lens. Motion blur: a rotating bar, a translating sphere (shutter starting on the frame, with a
ramped shutter curve), a deforming sphere (an animated Simple Deform), a camera pan, and the
shadow of a sphere flying by out of view.
Panoramic cameras: every Cycles 3.4 type, from the middle of a ring of objects. The film is
transparent, so alpha gives the silhouettes.

Usage: blender -b --factory-startup --python camera_parity_cases.py -- <out_dir> [case ...]
"""

import math
import os
import sys
import time

import bpy
import numpy as np

sys.path.insert(0, os.path.dirname(__file__))
import kit  # noqa: E402

# Both engines take the same samples; the seed varies only to measure the noise (the test's
# tolerance comes from two seeds' renders: tests/blender/test_blender_camera_parity.py).
SAMPLES = int(os.environ.get("MORPHO_PARITY_SAMPLES", "256"))
SEED = int(os.environ.get("MORPHO_PARITY_SEED", "0"))
SIZE = (96, 64)
PANO_SIZE = (96, 48)


def linear_keys(obj):
    for curve in obj.animation_data.action.fcurves:
        for key in curve.keyframe_points:
            key.interpolation = "LINEAR"


def move_along_x(obj, keys):
    """Linear location keys: (frame, x) pairs, y and z kept."""
    for frame, x in keys:
        obj.location.x = x
        obj.keyframe_insert("location", frame=frame)
    linear_keys(obj)


def sun(scene):
    kit.add_light(scene, "SUN", (2.0, -3.0, 5.0), (0.0, 0.0, 0.0), energy=3.0, angle=math.radians(1.0))


# ---- depth of field ----------------------------------------------------------------------------

def bokeh_scene(scene, **dof):
    """A lit sphere 6 m in front of an 85 mm lens, and bright specks from 2.5 to 14 m. At f/0.2
    (a 21 cm aperture radius) a speck's bokeh disk is 2-4 times its pinhole image, 8-22 px."""
    sun(scene)
    kit.add_object(scene, "Subject", kit.sphere_mesh("DofSubject", 0.6, 48, 24), (0.0, 0.0, 1.0),
                   material=kit.diffuse_material("DofOrange", (0.8, 0.35, 0.1)))
    speck = kit.sphere_mesh("Speck", 0.08, 16, 8)
    colors = [(1.0, 0.9, 0.6), (0.5, 0.8, 1.0), (1.0, 0.5, 0.7)]
    for i, (x, y, z) in enumerate([(-0.9, -3.5, 1.5), (0.8, -2.0, 0.6), (-0.4, 2.5, 1.9), (1.2, 5.0, 1.3),
                                   (-1.6, 8.0, 0.4), (0.3, -1.0, 0.2), (1.9, 1.0, 2.3), (-2.3, 4.0, 2.1)]):
        # Both engines also light the subject with them (emissive meshes are lights to sample).
        kit.add_object(scene, f"Speck{i}", speck, (x, y, z), material=kit.emission_material(f"Glow{i}", 10.0, colors[i % 3]))
    camera = kit.add_camera(scene, (0.0, -6.0, 1.2), (0.0, 0.0, 1.1), lens=85.0)
    camera.data.dof.use_dof = True
    camera.data.dof.focus_distance = 6.0
    camera.data.dof.aperture_fstop = 0.2
    for key, value in dof.items():
        setattr(camera.data.dof, key, value)
    return camera


def dof_focus_object(scene):
    camera = bokeh_scene(scene, aperture_fstop=0.3)
    # The speck 14 m away (object names are unique across scenes: "Speck4", "Speck4.001", ...).
    camera.data.dof.focus_object = next(o for o in scene.objects if o.name.startswith("Speck4"))


def dof_ortho(scene):
    # Cycles starts orthographic lens rays on the near plane: focus 5.9 + clip start 0.1 = 6 m.
    camera = bokeh_scene(scene, aperture_fstop=8.0, focus_distance=5.9)
    camera.data.type = "ORTHO"
    camera.data.ortho_scale = 5.0


# ---- motion blur ------------------------------------------------------------------------------

def motion_stage(scene):
    sun(scene)
    scene.render.use_motion_blur = True
    scene.render.motion_blur_shutter = 0.5
    scene.frame_set(1)


def motion_rotate(scene):
    motion_stage(scene)
    bar = kit.add_object(scene, "Bar", kit.cube_mesh("Bar", 1.0), (0.0, 0.0, 0.8),
                         material=kit.diffuse_material("BarBlue", (0.2, 0.4, 0.8)))
    bar.scale = (2.4, 1.2, 0.35)
    bar.cycles.motion_steps = 2  # 5 keys over the shutter: 20 degrees in steps of 5
    for frame, angle in ((0, 0.0), (2, 80.0)):
        bar.rotation_euler = (0.0, 0.0, math.radians(angle))
        bar.keyframe_insert("rotation_euler", frame=frame)
    linear_keys(bar)
    kit.add_camera(scene, (0.0, -5.0, 3.5), (0.0, 0.0, 0.6))


def motion_translate(scene):
    motion_stage(scene)
    scene.render.motion_blur_shutter = 0.8
    scene.cycles.motion_blur_position = "START"
    curve = scene.render.motion_blur_shutter_curve
    curve.curves[0].points[0].location = (0.0, 0.2)  # a ramp: more exposure late in the shutter
    curve.update()
    ball = kit.add_object(scene, "Ball", kit.sphere_mesh("Ball", 0.9, 48, 24), (0.0, 0.0, 0.8),
                          material=kit.diffuse_material("BallRed", (0.8, 0.2, 0.15)))
    move_along_x(ball, ((1, -0.2), (2, 0.2)))
    kit.add_camera(scene, (0.0, -6.0, 1.5), (0.0, 0.0, 0.8))


def motion_deform(scene):
    motion_stage(scene)
    blob = kit.add_object(scene, "Blob", kit.sphere_mesh("Blob", 0.7, 48, 24), (0.0, 0.0, 1.0),
                          material=kit.diffuse_material("BlobGreen", (0.2, 0.7, 0.3)))
    stretch = blob.modifiers.new("Stretch", "SIMPLE_DEFORM")
    stretch.deform_method = "STRETCH"
    stretch.deform_axis = "X"
    for frame, factor in ((0, -0.4), (2, 1.6)):
        stretch.factor = factor
        blob.keyframe_insert('modifiers["Stretch"].factor', frame=frame)
    linear_keys(blob)
    kit.add_camera(scene, (0.0, -6.0, 1.5), (0.0, 0.0, 1.0))


def motion_camera_pan(scene):
    motion_stage(scene)
    for i, (x, color) in enumerate(((-1.8, (0.8, 0.3, 0.1)), (0.0, (0.2, 0.6, 0.9)), (1.8, (0.6, 0.8, 0.2)))):
        kit.add_object(scene, f"Post{i}", kit.cube_mesh(f"Post{i}", 0.6), (x, 0.0, 0.6),
                       material=kit.diffuse_material(f"PostMat{i}", color))
    camera = kit.add_camera(scene, (0.0, -6.0, 1.0), (0.0, 0.0, 0.6))
    base = camera.rotation_euler.z
    for frame, turn in ((0, -8.0), (2, 8.0)):
        camera.rotation_euler.z = base + math.radians(turn)
        camera.keyframe_insert("rotation_euler", frame=frame)
    linear_keys(camera)


def motion_shadow(scene):
    """A sphere flying across above a grey floor under a sun straight down, out of the camera's
    view: only its shadow shows, blurred by the shadow rays' time (1.2 m of travel over the
    shutter against a 0.7 m shadow, so no floor point is in shadow for the whole shutter)."""
    motion_stage(scene)
    kit.add_light(scene, "SUN", (0.0, 0.0, 5.0), (0.0, 0.0, 0.0), energy=3.0, angle=math.radians(1.0))
    kit.add_object(scene, "ShadowFloor", kit.plane_mesh("ShadowFloor", 8.0), (0.0, 0.0, 0.0),
                   material=kit.diffuse_material("ShadowGrey", (0.7, 0.7, 0.7)))
    flyer = kit.add_object(scene, "Flyer", kit.sphere_mesh("Flyer", 0.35, 32, 16), (0.0, 0.0, 1.2),
                           material=kit.diffuse_material("FlyerRed", (0.8, 0.2, 0.15)))
    move_along_x(flyer, ((0, -2.4), (2, 2.4)))
    # Looking down 29 degrees at the shadow; the sphere is 45 degrees above the view axis.
    kit.add_camera(scene, (0.0, -1.0, 0.55), (0.0, 0.0, 0.0))


# ---- panoramic cameras ------------------------------------------------------------------------

def ring_scene(scene, panorama_type, **params):
    """Objects all around a camera at the origin, which looks along +Y (up is +Z)."""
    sun(scene)
    kit.add_object(scene, "Floor", kit.plane_mesh("PanoFloor", 6.0), (0.0, 0.0, -1.2),
                   material=kit.diffuse_material("PanoGrey", (0.6, 0.6, 0.6)))
    sphere = kit.sphere_mesh("PanoBall", 0.7, 32, 16)
    colors = [(0.8, 0.2, 0.1), (0.2, 0.7, 0.2), (0.2, 0.3, 0.9), (0.9, 0.8, 0.2), (0.7, 0.2, 0.8), (0.2, 0.8, 0.8)]
    for i in range(6):
        angle = i * math.pi / 3 + 0.3
        kit.add_object(scene, f"Ring{i}", sphere, (2.6 * math.cos(angle), 2.6 * math.sin(angle), 0.2 * (i % 3)),
                       material=kit.diffuse_material(f"RingMat{i}", colors[i]))
    kit.add_object(scene, "Overhead", kit.cube_mesh("PanoCube", 1.0), (0.4, 0.6, 2.2),
                   material=kit.diffuse_material("Overhead", (0.9, 0.5, 0.3)))
    camera = kit.add_camera(scene, (0.0, 0.0, 0.0), (0.0, 1.0, 0.0), clip_start=0.05)
    camera.data.type = "PANO"
    camera.data.cycles.panorama_type = panorama_type
    for key, value in params.items():
        setattr(camera.data.cycles, key, value)
    scene.render.resolution_x, scene.render.resolution_y = PANO_SIZE


def pano(panorama_type, **params):
    return lambda scene: ring_scene(scene, panorama_type, **params)


CASES = {
    "dof_round": lambda scene: bokeh_scene(scene),
    "dof_blades5": lambda scene: bokeh_scene(scene, aperture_blades=5, aperture_rotation=math.radians(20),
                                             aperture_ratio=1.4),
    "dof_focus_object": dof_focus_object,
    "dof_pinhole": lambda scene: bokeh_scene(scene, use_dof=False),
    "dof_ortho": dof_ortho,
    "motion_rotate": motion_rotate,
    "motion_translate": motion_translate,
    "motion_deform": motion_deform,
    "motion_camera_pan": motion_camera_pan,
    "motion_shadow": motion_shadow,
    "pano_equirectangular": pano("EQUIRECTANGULAR"),
    "pano_equirectangular_range": pano("EQUIRECTANGULAR", latitude_min=math.radians(-40),
                                       latitude_max=math.radians(70), longitude_min=math.radians(-150),
                                       longitude_max=math.radians(100)),
    "pano_fisheye_equidistant": pano("FISHEYE_EQUIDISTANT", fisheye_fov=math.radians(200)),
    "pano_fisheye_equisolid": pano("FISHEYE_EQUISOLID", fisheye_lens=8.0, fisheye_fov=math.radians(180)),
    "pano_fisheye_polynomial": pano("FISHEYE_LENS_POLYNOMIAL", fisheye_fov=math.radians(160),
                                    fisheye_polynomial_k1=-0.06),
    "pano_mirrorball": pano("MIRRORBALL"),
}


def render_both(name, scene, out_dir):
    # A bokeh disk gets light from a few lens samples per pixel: twice the samples there.
    samples = 2 * SAMPLES if name.startswith("dof_") else SAMPLES
    errors, seconds = {}, {}
    for engine in ("cycles", "morpho"):
        if engine == "cycles":
            kit.configure_cycles(scene, samples=samples, max_bounces=0, seed=SEED)
            scene.cycles.light_sampling_threshold = 0.0
        else:
            scene.render.engine = "MORPHO"
            scene.morpho.samples = samples
            scene.morpho.seed = SEED
            scene.morpho.integrator = "PATH"
            scene.morpho.max_bounces = 0  # Cycles' bounces 0: direct light and what the camera sees
        path = os.path.join(out_dir, f"{name}_{engine}.exr")
        print(f"@@case {name} {engine}", flush=True)
        start = time.perf_counter()
        error = kit.render_exr(scene, path)
        seconds[engine] = time.perf_counter() - start
        if error:
            errors[engine] = error
        else:
            np.save(os.path.join(out_dir, f"{name}_{engine}.npy"), kit.load_pixels(path))
    return errors, seconds


def main():
    args = kit.script_args()
    out_dir, names = args[0], set(args[1:])
    kit.enable_morpho()
    results = {}
    for name, build in CASES.items():
        if names and name not in names:
            continue
        scene = kit.new_scene(name, *SIZE)
        scene.render.film_transparent = True
        build(scene)
        errors, seconds = render_both(name, scene, out_dir)
        results[name] = {"errors": errors, "seconds": seconds, "frame": scene.frame_current}
    kit.write_json(os.path.join(out_dir, "results.json"), results)


main()
