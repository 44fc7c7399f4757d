"""A core result's passes as a view layer holds them (Blender's names, (H, W, C) each). No bpy,
and numpy only where an image must be made (the hybrid passes of a render without spectral
work): the farm's tiles (farm/morpho_farm/tile_render.py) take the core's images as memoryviews
(Scene.render(arrays="memoryview")) and never import numpy; engine/result.py re-exports these
for Blender's render result."""


def _with_channel_axis(mask, height, width):
    """An (H, W) image as (H, W, 1): numpy's reshape, or a memoryview cast (no copy)."""
    if isinstance(mask, memoryview):
        return mask.cast("B").cast(mask.format, (height, width, 1))
    return mask.reshape(height, width, 1)


def hybrid_passes(output):
    """The hybrid passes of a core result, (H, W, C) each: the core's rgb_part, spectral_part
    and spectral_mask, or, for a render without spectral work (they are None), the whole image
    as the RGB part and zeros for the others."""
    combined = output["combined"]
    height, width = combined.shape[:2]
    rgb_part = output.get("rgb_part")
    if rgb_part is None:
        import numpy as np

        return {"Morpho RGB Part": np.asarray(combined)[..., :3].copy(),  # a copy: Combined may be flipped in place
                "Morpho Spectral Part": np.zeros((height, width, 3), np.float32),
                "Morpho Spectral Mask": np.zeros((height, width, 1), np.float32)}
    return {"Morpho RGB Part": rgb_part, "Morpho Spectral Part": output["spectral_part"],
            "Morpho Spectral Mask": _with_channel_axis(output["spectral_mask"], height, width)}


def layer_passes(output, names, use_pass_hybrid):
    """({name: (H, W, C) image} of the passes `names` a core result holds, [names it lacks]):
    Combined, the hybrid passes when the view layer shows them, and the core's data and light
    passes. The farm's tiles save these (farm/morpho_farm/tile_render.py)."""
    passes = {"Combined": output["combined"]}
    if use_pass_hybrid:
        passes.update(hybrid_passes(output))
    passes.update(output.get("passes", {}))
    return {name: passes[name] for name in names if name in passes}, [name for name in names if name not in passes]
