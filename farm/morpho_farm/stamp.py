"""Blender's metadata ("stamp") fields of a rendered image, as Blender 3.4 writes them into an
EXR header (blenkernel/intern/image.cc stampdata, the fields of Output Properties > Metadata),
so that a frame the farm merges without Blender carries the header Blender's merge would
write. Plain Python: the values Blender would use come from the export (in Blender, see
blender_task.py), the formatting is here, and the fields that belong to the moment the frame is
written (Date, Render Time, Memory, Hostname) are filled by the merge.
"""

import math
import os
import struct
import time

DYNAMIC = ("Date", "RenderTime", "Memory", "Hostname")
DYNAMIC_FLAGS = ("use_stamp_date", "use_stamp_render_time", "use_stamp_memory", "use_stamp_hostname")


def _f32(value):
    """value rounded to a C float, as Blender's float arithmetic holds it."""
    return struct.unpack("<f", struct.pack("<f", value))[0]


def integer_digits(value):
    """BLI integer_digits_i: the decimal digits of a positive int."""
    return int(math.floor(math.log10(value))) + 1


def frame_digits(frame_end):
    return integer_digits(frame_end) if frame_end > 9 else 1


def frame_text(frame, frame_end):
    """"Frame": the frame padded to the digits of the scene's last frame."""
    return f"{frame:0{frame_digits(frame_end)}d}"


def frame_range_text(frame_start, frame_end):
    """"FrameRange": unpadded (what Blender 3.4 writes: "1:250")."""
    return f"{frame_start}:{frame_end}"


def smpte_timecode(frame, fps):
    """"Time": BLI_timecode_string_from_time in full SMPTE (the style the stamp uses) of
    FRA2TIME(frame), with the C float rounding Blender does."""
    seconds_float = _f32(frame / fps)
    sign = ""
    if seconds_float < 0:
        sign, seconds_float = "-", -seconds_float
    hours = minutes = 0
    if seconds_float >= 3600.0:
        hours = int(seconds_float) // 3600
        seconds_float = _f32(math.fmod(seconds_float, 3600.0))
    if seconds_float >= 60.0:
        minutes = int(seconds_float) // 60
        seconds_float = _f32(math.fmod(seconds_float, 60.0))
    seconds = int(seconds_float)
    fraction = _f32((seconds_float - seconds) * fps)
    frames = int(math.floor(fraction + 0.5))           # round_fl_to_int
    return f"{sign}{hours:02d}:{minutes:02d}:{seconds:02d}:{frames:02d}"


def render_time_text(seconds):
    """"RenderTime": BLI_timecode_string_from_time_simple (mm:ss.hh, hours when there are)."""
    whole = int(seconds)
    hours, minutes, secs = whole // 3600, (whole // 60) % 60, whole % 60
    hundredths = int(math.fmod(seconds, 1.0) * 100)
    if hours:
        return f"{hours:02d}:{minutes:02d}:{secs:02d}.{hundredths:02d}"
    return f"{minutes:02d}:{secs:02d}.{hundredths:02d}"


def date_text(now=None):
    return time.strftime("%Y/%m/%d %H:%M:%S", time.localtime(now))


def dynamic_fields(wanted, render_seconds, now=None):
    """The fields of `wanted` (a subset of DYNAMIC) for a frame written now. "Memory" is the
    render engine's reported peak, which Morpho does not report to Blender: Blender writes
    "0.00M" for a Morpho frame, and so does the merge."""
    values = {"Date": date_text(now), "RenderTime": render_time_text(render_seconds),
              "Memory": f"{0.0:.2f}M", "Hostname": os.uname().nodename}
    return {name: values[name] for name in wanted}


def stamp_fields(scene, frame, filepath):
    """The metadata Blender writes for frame `frame` of `scene` (a bpy Scene, its frame set;
    Output Properties > Metadata) that the export can know: {field: value}, and the fields the
    merge fills when it writes ([names]). `filepath`: bpy.data.filepath."""
    render = scene.render
    camera = scene.camera
    fields = {}
    dynamic = [name for name, flag in zip(DYNAMIC, DYNAMIC_FLAGS) if getattr(render, flag)]
    if render.use_stamp_filename:
        fields["File"] = filepath or "<untitled>"
    if render.use_stamp_note:
        fields["Note"] = render.stamp_note_text
    if render.use_stamp_marker:
        names = [marker.name for marker in scene.timeline_markers if marker.frame == frame]
        fields["Marker"] = names[0] if names else "<none>"
    if render.use_stamp_time:
        fields["Time"] = smpte_timecode(frame, render.fps / render.fps_base)
    if render.use_stamp_frame_range:
        fields["FrameRange"] = frame_range_text(scene.frame_start, scene.frame_end)
    if render.use_stamp_frame:
        fields["Frame"] = frame_text(frame, scene.frame_end)
    if render.use_stamp_camera:
        fields["Camera"] = camera.name if camera is not None else "<none>"
    if render.use_stamp_lens:
        fields["Lens"] = f"{camera.data.lens:.2f}" if camera is not None and camera.type == "CAMERA" else "<none>"
    if render.use_stamp_scene:
        fields["Scene"] = scene.name
    return fields, dynamic
