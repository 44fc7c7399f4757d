"""A view layer's passes -> what Morpho renders and what Blender registers.

Names, channel ids and pass types are Cycles 3.4's (intern/cycles/blender/addon/engine.py,
list_render_passes), so a compositor tree or a multilayer EXR pipeline made for Cycles reads
Morpho's passes unchanged. The view layer's own properties (use_pass_z, ..., Cryptomatte) are
Blender's, shared with Cycles and EEVEE; Morpho's own (the hybrid passes) live on
view_layer.morpho. No bpy here: the functions read attributes, so tests pass plain objects.
"""

# (view layer property, Blender pass name, channel ids, pass type), in Cycles' order.
DATA_PASSES = (
    ("use_pass_z", "Depth", "Z", "VALUE"),
    ("use_pass_mist", "Mist", "Z", "VALUE"),
    ("use_pass_position", "Position", "XYZ", "VECTOR"),
    ("use_pass_normal", "Normal", "XYZ", "VECTOR"),
    ("use_pass_vector", "Vector", "XYZW", "VECTOR"),
    ("use_pass_uv", "UV", "UVA", "VECTOR"),
    ("use_pass_object_index", "IndexOB", "X", "VALUE"),
    ("use_pass_material_index", "IndexMA", "X", "VALUE"),
)
LIGHT_PASSES = (
    ("use_pass_diffuse_direct", "DiffDir", "RGB", "COLOR"),
    ("use_pass_diffuse_indirect", "DiffInd", "RGB", "COLOR"),
    ("use_pass_diffuse_color", "DiffCol", "RGB", "COLOR"),
    ("use_pass_glossy_direct", "GlossDir", "RGB", "COLOR"),
    ("use_pass_glossy_indirect", "GlossInd", "RGB", "COLOR"),
    ("use_pass_glossy_color", "GlossCol", "RGB", "COLOR"),
    ("use_pass_transmission_direct", "TransDir", "RGB", "COLOR"),
    ("use_pass_transmission_indirect", "TransInd", "RGB", "COLOR"),
    ("use_pass_transmission_color", "TransCol", "RGB", "COLOR"),
    ("use_pass_emit", "Emit", "RGB", "COLOR"),
    ("use_pass_environment", "Env", "RGB", "COLOR"),
    ("use_pass_shadow", "Shadow", "RGB", "COLOR"),
    ("use_pass_ambient_occlusion", "AO", "RGB", "COLOR"),
)
# The core fills the light passes once the path-tracing integrator writes PassContributions
# (core/render/pass_contributions.h); until then they are not registered, and a layer that asks
# for them is told so.
LIGHT_PASSES_WRITTEN = False
CRYPTOMATTE_PASSES = (
    ("use_pass_cryptomatte_object", "CryptoObject"),
    ("use_pass_cryptomatte_material", "CryptoMaterial"),
    ("use_pass_cryptomatte_asset", "CryptoAsset"),
)
# Morpho's hybrid passes (Dong et al. 2006): Combined = RGB part + spectral part (as RGB).
HYBRID_PASSES = (
    ("Morpho RGB Part", "RGB", "COLOR"),
    ("Morpho Spectral Part", "RGB", "COLOR"),
    ("Morpho Spectral Mask", "X", "VALUE"),
)
COMBINED = ("Combined", "RGBA", "COLOR")
CRYPTOMATTE_MAX_LEVELS = 16
# Blender's World > Mist Pass falloff as Cycles' exponent (blender/sync.cpp).
MIST_FALLOFF = {"QUADRATIC": 2.0, "LINEAR": 1.0, "INVERSE_QUADRATIC": 0.5}
# Cycles' film defaults, used when the scene has no world.
NO_WORLD_MIST = {"start": 0.0, "depth": 100.0, "falloff": 1.0}


def cryptomatte_pass_count(levels):
    """Passes per Cryptomatte type: two levels (ID, coverage pairs) each, as Cycles."""
    return (min(CRYPTOMATTE_MAX_LEVELS, max(int(levels), 0)) + 1) // 2


def _on(view_layer, prop):
    return bool(getattr(view_layer, prop, False))


def render_passes(view_layer):
    """(name, channel ids, type) of every pass of the layer's render result, Combined first, in
    the order Cycles registers them. update_render_passes and the result writer both use it."""
    yield COMBINED
    for prop, name, ids, kind in DATA_PASSES:
        if _on(view_layer, prop):
            yield name, ids, kind
    if LIGHT_PASSES_WRITTEN:
        for prop, name, ids, kind in LIGHT_PASSES:
            if _on(view_layer, prop):
                yield name, ids, kind
    count = cryptomatte_pass_count(getattr(view_layer, "pass_cryptomatte_depth", 0))
    for prop, name in CRYPTOMATTE_PASSES:
        if _on(view_layer, prop):
            for level in range(count):
                yield f"{name}{level:02d}", "rgba", "COLOR"
    morpho = getattr(view_layer, "morpho", None)
    if morpho is not None and morpho.use_pass_hybrid:
        yield from HYBRID_PASSES


def mist_settings(world):
    """The world's mist as the core takes it (Cycles ignores Height and Use Mist)."""
    if world is None:
        return dict(NO_WORLD_MIST)
    mist = world.mist_settings
    return {"start": float(mist.start), "depth": float(mist.depth), "falloff": MIST_FALLOFF.get(mist.falloff, 1.0)}


def pass_settings(view_layer, world):
    """The render settings' pass keys for this layer ({"passes", "mist", "cryptomatte_levels"})
    and the warnings for what the layer asks for that Morpho does not write."""
    names = [name for prop, name, _, _ in DATA_PASSES if _on(view_layer, prop)]
    names += [name for prop, name in CRYPTOMATTE_PASSES if _on(view_layer, prop)]
    warnings = []
    light = [name for prop, name, _, _ in LIGHT_PASSES if _on(view_layer, prop)]
    if light and LIGHT_PASSES_WRITTEN:
        names += light
    elif light:
        warnings.append(f"view layer '{view_layer.name}': Morpho does not write the light passes yet "
                        f"({', '.join(light)}); they come with the path-tracing integrator")
    if _on(view_layer, "use_pass_vector"):
        warnings.append(f"view layer '{view_layer.name}': the Vector pass holds zero motion (Morpho does "
                        "not export motion yet): exact only for a still scene and camera")
    cycles = getattr(view_layer, "cycles", None)
    if cycles is not None and getattr(cycles, "denoising_store_passes", False):
        warnings.append(f"view layer '{view_layer.name}': Morpho does not write the Denoising Data passes")
    settings = {"passes": names, "mist": mist_settings(world),
                "cryptomatte_levels": int(getattr(view_layer, "pass_cryptomatte_depth", 6))}
    return settings, warnings


def cryptomatte_metadata(layer_name, manifests, prefix_of):
    """The render result's metadata for the Cryptomatte node (as Cycles stamps it,
    blender/session.cpp add_cryptomatte_layer): {field: value}. manifests: {"CryptoObject":
    JSON}; prefix_of: layer name -> "cryptomatte/<7 hex>/" (morpho_core.cryptomatte_metadata_prefix)."""
    fields = {}
    for kind, manifest in manifests.items():
        name = f"{layer_name}.{kind}"
        prefix = prefix_of(name)
        fields[prefix + "name"] = name
        fields[prefix + "hash"] = "MurmurHash3_32"
        fields[prefix + "conversion"] = "uint32_to_float32"
        fields[prefix + "manifest"] = manifest
    return fields
