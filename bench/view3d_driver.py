"""Inside Blender with a window: the 3D view the viewport benches drive (bench/blender_viewport.py,
bench/blender_viewport_redraw.py), maximised without its panels, overlays off, camera view."""

import bpy


def view3d():
    """(window, area, WINDOW region, space, region_3d) of the largest 3D view."""
    window = bpy.context.window_manager.windows[0]
    area = max((a for a in window.screen.areas if a.type == "VIEW_3D"), key=lambda a: a.width * a.height)
    region = next(r for r in area.regions if r.type == "WINDOW")
    return window, area, region, area.spaces.active, area.spaces.active.region_3d


def maximise():
    """Maximises the 3D view without its panels; Blender applies it at its next redraw."""
    window, area, region, _, _ = view3d()
    with bpy.context.temp_override(window=window, area=area, region=region):
        bpy.ops.screen.screen_full_area(use_hide_panels=True)


def camera_view_without_overlays():
    """After maximise() took effect: overlays off, the camera view; returns view3d()."""
    window, area, region, space, rv3d = view3d()
    space.overlay.show_overlays = False
    rv3d.view_perspective = "CAMERA"
    return window, area, region, space, rv3d
