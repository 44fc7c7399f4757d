"""Inside Blender: the camera and motion blur export and bad input.

1. Export (scripts/export_probe.py, export_scene with the engine's frame_set): the motion keys each
   object, deforming mesh and the camera get, at which frames, and that the frame comes back.
2. Bad input rendered with Morpho (bpy.ops.render.render): f-stop 0, focus distance 0, a focus
   object behind the camera, shutter 0 and 2 frames, a mesh whose topology changes within the
   shutter, an equirectangular camera with an empty latitude range. Each case's output is
   between "@@case <name>" and "@@end <name>" lines so the test can read its warnings.

Writes <out>/results.json and <out>/<case>.npy (rendered images, row 0 = top).

Usage: blender -b --factory-startup --python camera_cases.py -- <out_dir>
"""

import math
import os
import sys

import bpy
import numpy as np

sys.path.insert(0, os.path.dirname(__file__))
import export_probe  # noqa: E402
import kit  # noqa: E402


def keyed(obj, path, frames_values):
    for frame, value in frames_values:
        setattr(obj, path, value)
        obj.keyframe_insert(path, frame=frame)
    for curve in obj.animation_data.action.fcurves:
        for key in curve.keyframe_points:
            key.interpolation = "LINEAR"


def motion_stage(scene, frame=3):
    scene.render.use_motion_blur = True
    scene.render.motion_blur_shutter = 0.5
    scene.frame_set(frame)
    # bpy.ops.render.render(scene=...) renders at the context scene's frame (Blender 3.4)
    bpy.context.scene.frame_current = frame
    kit.add_light(scene, "SUN", (0.0, 0.0, 5.0), energy=2.0)


def build_export_scene(scene):
    """x = 2 frame for 'Mover'; a deforming 'Blob'; 'Still' does not move; 'Opted' moves with its
    motion blur off; the camera rises z = frame."""
    motion_stage(scene)
    mover = kit.add_object(scene, "Mover", kit.cube_mesh("MoverMesh", 0.5))
    keyed(mover, "location", [(0, (0.0, 0.0, 0.0)), (10, (20.0, 0.0, 0.0))])
    blob = kit.add_object(scene, "Blob", kit.sphere_mesh("BlobMesh", 0.5, 8, 4), (0.0, 3.0, 0.0))
    stretch = blob.modifiers.new("Stretch", "SIMPLE_DEFORM")
    stretch.deform_method = "STRETCH"
    for frame, factor in ((0, 0.0), (10, 1.0)):
        stretch.factor = factor
        blob.keyframe_insert('modifiers["Stretch"].factor', frame=frame)
    kit.add_object(scene, "Still", kit.cube_mesh("StillMesh", 0.5), (0.0, -3.0, 0.0))
    opted = kit.add_object(scene, "Opted", kit.cube_mesh("OptedMesh", 0.5), (0.0, 6.0, 0.0))
    keyed(opted, "location", [(0, (0.0, 6.0, 0.0)), (10, (10.0, 6.0, 0.0))])
    opted.cycles.use_motion_blur = False
    camera = kit.add_camera(scene, (0.0, -10.0, 3.0), (0.0, 0.0, 0.0))
    keyed(camera, "location", [(0, (0.0, -10.0, 0.0)), (10, (0.0, -10.0, 10.0))])


def export_center(scene):
    build_export_scene(scene)


def export_start(scene):
    """Shutter opening on frame 3, 5 keys for 'Mover' (motion steps 2)."""
    build_export_scene(scene)
    scene.cycles.motion_blur_position = "START"
    next(o for o in scene.objects if o.name.startswith("Mover")).cycles.motion_steps = 2


def export_summary(data):
    meshes = {mesh.name: None if mesh.motion_vertices is None else list(mesh.motion_vertices.shape)
              for mesh in data.meshes.values()}
    return {
        "instances": {i.name: {"matrix": i.matrix, "motion": i.motion} for i in data.instances},
        "mesh_motion": meshes,
        "camera_motion": data.camera.get("motion"),
        "camera_matrix": data.camera["matrix"],
        "shutter_curve": len(data.camera.get("shutter_curve") or []),
        "warnings": data.warnings,
    }


# ---- bad input, rendered with Morpho ---------------------------------------------------------

def subject(scene):
    kit.add_light(scene, "SUN", (1.0, -2.0, 5.0), energy=3.0)
    kit.add_object(scene, "Ground", kit.plane_mesh("BadGround", 20.0),
                   material=kit.diffuse_material("BadGrey", (0.6, 0.6, 0.6)))
    ball = kit.add_object(scene, "Ball", kit.sphere_mesh("BadBall", 0.7, 24, 12), (0.0, 0.0, 0.7),
                          material=kit.diffuse_material("BadRed", (0.8, 0.2, 0.1)))
    camera = kit.add_camera(scene, (0.0, -5.0, 1.5), (0.0, 0.0, 0.6))
    return ball, camera


def bad_fstop_zero(scene):
    _, camera = subject(scene)
    camera.data.dof.use_dof = True
    camera.data.dof.aperture_fstop = 0.0


def bad_focus_zero(scene):
    _, camera = subject(scene)
    camera.data.dof.use_dof = True
    camera.data.dof.focus_distance = 0.0


def bad_focus_behind(scene):
    _, camera = subject(scene)
    camera.data.dof.use_dof = True
    behind = bpy.data.objects.new("Behind", None)
    kit.link(scene, behind)
    behind.location = (0.0, -9.0, 1.5)  # 4 m behind the camera
    camera.data.dof.focus_object = behind


def bad_shutter_zero(scene):
    ball, _ = subject(scene)
    motion_stage(scene, 1)
    scene.render.motion_blur_shutter = 0.0
    keyed(ball, "location", [(0, (-2.0, 0.0, 0.7)), (2, (2.0, 0.0, 0.7))])


def bad_shutter_long(scene):
    bad_shutter_zero(scene)
    scene.render.motion_blur_shutter = 2.0


def bad_topology(scene):
    """An Array whose count is animated (so the mesh counts as deforming) changes the vertex
    count within the shutter."""
    ball, _ = subject(scene)
    motion_stage(scene, 1)
    array = ball.modifiers.new("Array", "ARRAY")
    array.count = 1
    ball.keyframe_insert('modifiers["Array"].count', frame=1)
    array.count = 3
    ball.keyframe_insert('modifiers["Array"].count', frame=2)


def bad_empty_latitude(scene):
    _, camera = subject(scene)
    camera.data.type = "PANO"
    camera.data.cycles.panorama_type = "EQUIRECTANGULAR"
    camera.data.cycles.latitude_min = camera.data.cycles.latitude_max = math.radians(-10.0)


def main():
    out_dir = kit.script_args()[0]
    results = {}
    for name, build in (("export_center", export_center), ("export_start", export_start)):
        bpy.context.scene.frame_current = 1
        scene = kit.new_scene(name, 8, 6, engine=export_probe.ENGINE)
        build(scene)
        captured, error = export_probe.export(scene, os.path.join(out_dir, f"{name}.exr"))
        results[name] = {"error": error} if captured is None else export_summary(captured)
        results[name]["frame_after"] = [scene.frame_current, scene.frame_subframe]
    bad = {name: function for name, function in globals().items() if name.startswith("bad_")}
    for name, build in bad.items():
        bpy.context.scene.frame_current = 1
        scene = kit.new_scene(name, 48, 32)
        scene.morpho.samples = 8
        build(scene)
        frame = scene.frame_current
        print(f"@@case {name}", flush=True)
        path = os.path.join(out_dir, f"{name}.exr")
        error = kit.render_exr(scene, path)
        results[name] = {"error": error, "frame_before": frame, "frame_after": scene.frame_current}
        if error is None:
            np.save(os.path.join(out_dir, f"{name}.npy"), kit.load_pixels(path))
        print(f"@@end {name}", flush=True)
    kit.write_json(os.path.join(out_dir, "results.json"), results)


main()
