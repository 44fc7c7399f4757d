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
    ("use_pass_ambient_occlusion", "AO", "RGB", "COLOR"),
)
# Cycles 3.4 has no Shadow pass (Cycles X dropped it; EEVEE's use_pass_shadow stays unregistered).
# Light passes whose hybrid colour splits into an RGB and a spectral part (radiances: not the
# Color passes, which are reflectances, nor AO).
LIGHT_PASSES_WITH_PARTS = ("DiffDir", "DiffInd", "GlossDir", "GlossInd", "TransDir", "TransInd", "Emit", "Env")
# Only the path-tracing integrator fills the light passes (core/render/pass_contributions.h).
LIGHT_PASS_INTEGRATORS = ("PATH",)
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


def light_passes_written(scene):
    """Whether the scene's integrator writes the light passes (scene None: the default, Path)."""
    morpho = getattr(scene, "morpho", None)
    return morpho is None or getattr(morpho, "integrator", "PATH") in LIGHT_PASS_INTEGRATORS


def render_passes(view_layer, scene=None):
    """(name, channel ids, type) of every pass of the layer's render result, Combined first, in
    the order Cycles registers them. update_render_passes and the result writer both use it.
    With the hybrid passes on, each radiance light pass is followed by its two parts."""
    yield COMBINED
    for prop, name, ids, kind in DATA_PASSES:
        if _on(view_layer, prop):
            yield name, ids, kind
    morpho = getattr(view_layer, "morpho", None)
    hybrid = morpho is not None and morpho.use_pass_hybrid
    if light_passes_written(scene):
        for prop, name, ids, kind in LIGHT_PASSES:
            if _on(view_layer, prop):
                yield name, ids, kind
                if hybrid and name in LIGHT_PASSES_WITH_PARTS:
                    yield f"Morpho {name} RGB Part", ids, kind
                    yield f"Morpho {name} Spectral Part", ids, kind
    count = cryptomatte_pass_count(getattr(view_layer, "pass_cryptomatte_depth", 0))
    for prop, name in CRYPTOMATTE_PASSES:
        if _on(view_layer, prop):
            for level in range(count):
                yield f"{name}{level:02d}", "rgba", "COLOR"
    if hybrid:
        yield from HYBRID_PASSES


def mist_settings(world):
    """The world's mist as the core takes it (Cycles ignores Height and Use Mist)."""
    if world is None:
        return dict(NO_WORLD_MIST)
    mist = world.mist_settings
    return {"start": float(mist.start), "depth": float(mist.depth), "falloff": MIST_FALLOFF.get(mist.falloff, 1.0)}


def ao_distance(world):
    """World > Ambient Occlusion > Distance, the AO pass's ray length (Cycles' ao_distance);
    Blender's default 10 without a world."""
    return float(world.light_settings.distance) if world is not None else 10.0


def pass_settings(view_layer, world, scene=None):
    """The render settings' pass keys for this layer ({"passes", "mist", "cryptomatte_levels",
    "ao_distance"}) and the warnings for what the layer asks for that Morpho does not write."""
    names = [name for prop, name, _, _ in DATA_PASSES if _on(view_layer, prop)]
    names += [name for prop, name in CRYPTOMATTE_PASSES if _on(view_layer, prop)]
    warnings = []
    light = [name for prop, name, _, _ in LIGHT_PASSES if _on(view_layer, prop)]
    if light and light_passes_written(scene):
        names += light
    elif light:
        warnings.append(f"view layer '{view_layer.name}': the light passes ({', '.join(light)}) are written "
                        "by the Path Tracing integrator only (Render > Light Paths > Integrator)")
    render = getattr(scene, "render", None)
    if _on(view_layer, "use_pass_vector") and bool(getattr(render, "use_motion_blur", False)):
        # Measured in Blender 3.4.1: Cycles writes a Vector pass of zeros with motion blur on.
        warnings.append(f"view layer '{view_layer.name}': the Vector pass is empty with Motion Blur on, as in "
                        "Cycles (turn Motion Blur off for motion vectors)")
    cycles = getattr(view_layer, "cycles", None)
    if cycles is not None and getattr(cycles, "denoising_store_passes", False):
        warnings.append(f"view layer '{view_layer.name}': Morpho does not write the Denoising Data passes")
    settings = {"passes": names, "mist": mist_settings(world),
                "cryptomatte_levels": int(getattr(view_layer, "pass_cryptomatte_depth", 6)),
                "ao_distance": ao_distance(world)}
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
