"""Inside Blender: a render engine that only runs Morpho's export on the RENDER depsgraph (with
its frame_set, for motion blur) and renders nothing; CAPTURED[scene name] is the SceneData (or
the exception the export raised)."""

import bpy

import kit

kit.enable_morpho()
from morpho.export.depsgraph import export_scene  # noqa: E402

CAPTURED = {}
ENGINE = "MORPHO_EXPORT_PROBE"


class ExportProbe(bpy.types.RenderEngine):
    bl_idname = ENGINE
    bl_label = "Morpho export probe"

    def render(self, depsgraph):
        scene = depsgraph.scene
        try:
            CAPTURED[scene.name] = export_scene(depsgraph, self.camera_override or scene.camera,
                                                frame_set=self.frame_set)
        except Exception as error:  # recorded for the test to inspect
            CAPTURED[scene.name] = error
        result = self.begin_result(0, 0, self.resolution_x, self.resolution_y)
        self.end_result(result)


bpy.utils.register_class(ExportProbe)


def export(scene, exr_path):
    """Renders `scene` with the probe; (SceneData or None, error text or None)."""
    scene.render.engine = ENGINE
    error = kit.render_exr(scene, exr_path)
    captured = CAPTURED.get(scene.name)
    if isinstance(captured, Exception):
        return None, repr(captured)
    return captured, (error if captured is None else None)
