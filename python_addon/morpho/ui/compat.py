"""Adds "MORPHO" to the COMPAT_ENGINES of the built-in panels whose settings Morpho honours.

Like Cycles (cycles/ui.py, get_panels): every panel meant for all engines (marked
'BLENDER_RENDER') except those for features Morpho does not have, plus the EEVEE panels that
draw exactly the light, material and world settings Morpho reads.
"""

import bpy

ENGINE = "MORPHO"

# Built-in panels that draw the settings Morpho exports: light (colour, power, radius, angle,
# shape; spot shape below it), material slots and surface (node inputs or viewport colour),
# world surface, the camera's depth of field (Blender's own dof settings, as Cycles reads them);
# and the material preview, which Morpho renders (bl_use_preview).
EXTRA_PANELS = (
    "MATERIAL_PT_preview",
    "DATA_PT_EEVEE_light",
    "DATA_PT_spot",
    "DATA_PT_camera_dof",
    "DATA_PT_camera_dof_aperture",
    "EEVEE_MATERIAL_PT_context_material",
    "EEVEE_MATERIAL_PT_surface",
    "EEVEE_WORLD_PT_surface",
)

# Generic panels Morpho leaves out: duplicates of DATA_PT_EEVEE_light's content, light falloff
# curves and light probes (not used).
EXCLUDED_PANELS = {
    "DATA_PT_light",
    "DATA_PT_area",
    "DATA_PT_falloff_curve",
    "DATA_PT_context_lightprobe",
    "DATA_PT_lightprobe",
    "DATA_PT_lightprobe_display",
    "DATA_PT_lightprobe_parallax",
    "DATA_PT_lightprobe_visibility",
}
EXCLUDED_FRAGMENTS = ("freestyle",)  # Freestyle line rendering is not supported

_added = []


def _excluded(panel):
    name = panel.__name__
    return name in EXCLUDED_PANELS or any(f in name.lower() for f in EXCLUDED_FRAGMENTS)


def compatible_panels():
    """The built-in panel classes that should show for Morpho.

    Some panels share one COMPAT_ENGINES set (Blender builds NODE_DATA_PT_light from
    DATA_PT_light's class dict): a set that an excluded panel uses is never changed.
    """
    panels = [p for p in bpy.types.Panel.__subclasses__() if p.is_registered]
    excluded_sets = {id(p.COMPAT_ENGINES) for p in panels
                     if _excluded(p) and hasattr(p, "COMPAT_ENGINES")}
    chosen = [p for p in panels if "BLENDER_RENDER" in getattr(p, "COMPAT_ENGINES", ())]
    chosen += [getattr(bpy.types, name) for name in EXTRA_PANELS if hasattr(bpy.types, name)]
    return [p for p in chosen if id(p.COMPAT_ENGINES) not in excluded_sets]


def register():
    for panel in compatible_panels():
        engines = getattr(panel, "COMPAT_ENGINES", None)
        if isinstance(engines, set) and ENGINE not in engines:
            engines.add(ENGINE)
            _added.append(panel)


def unregister():
    while _added:
        _added.pop().COMPAT_ENGINES.discard(ENGINE)
