"""Plain scene data (export/scene_data.py) -> a morpho_core.Scene. No bpy: the core module is
passed in, so tests drive it with the module built in build/python.

The core validates what the export cannot without it (a CSV file's content, a spectrum that is
negative somewhere, a film it cannot build): with a `warn` callback, a material element, light
spectrum or world spectrum the core rejects is left out with the core's message, and the rest
renders, as Cycles renders a material whose texture is missing.
"""


def _without_program(desc):
    """The material with constant inputs only (its per-hit inputs and program left out)."""
    elements = [{k: v for k, v in e.items() if k != "inputs"} for e in desc.get("elements", [])]
    return {k: v for k, v in dict(desc, elements=elements).items() if k not in ("program", "normal")}


def add_material(core, desc, warn, add):
    """add(desc) with the whole material, or, when the core rejects it and `warn` is given,
    without its shader program (textures, node inputs), then with the elements the core accepts
    (each rejected one reported). Returns add's result."""
    try:
        return add(desc)
    except ValueError as error:
        if warn is None:
            raise
        if "program" in desc:
            warn(f"{error}; the material's textures and node inputs are left out")
            desc = _without_program(desc)
            try:
                return add(desc)
            except ValueError:
                pass
    # Find the elements the core rejects, on a scratch scene, and keep the others.
    kept = []
    for element in desc.get("elements", []):
        try:
            core.Scene().add_material({"name": desc.get("name", ""), "elements": [element]})
        except ValueError as error:
            warn(f"{error}; the element ({element.get('type', '?')}) is left out")
        else:
            kept.append(element)
    return add(dict(desc, elements=kept))


def add_emitter(add, desc, what, warn):
    """Adds a light or the world through add(desc); True when something was added. With `warn`,
    one whose spectrum the core rejects is added with its RGB colour; a light the core rejects
    otherwise (a NaN-driven matrix or strength, scale 0 for a sun, spot or area light, a strength
    beyond what an image holds) is left out, as Cycles skips it (False), and a rejected world is
    black."""
    try:
        add(desc)
        return True
    except ValueError as error:
        if warn is None:
            raise
        message = str(error)
        # The core's message names the light already when the light has a name.
        named = message if message.lower().startswith(what.lower()) else f"{what}: {message}"
        if "spectrum" in desc and "'matrix'" not in message:
            warn(f"{named}; its RGB colour is used instead")
            return add_emitter(add, {key: value for key, value in desc.items() if key != "spectrum"}, what, warn)
        if what != "the world":
            warn(f"{named}; the light is left out")
            return False
        warn(f"{named}; the world is black instead")
        add({"color": [0.0, 0.0, 0.0]})
        return True


def edits_from_scene_data(data):
    """A whole SceneData as the edits that build it from nothing (instances keyed by index)."""
    from ..export.caches.edits import SceneEdits

    return SceneEdits(meshes=dict(data.meshes), materials=dict(data.materials),
                      instances={(i,): instance for i, instance in enumerate(data.instances)},
                      lights={(i,): light for i, light in enumerate(data.lights)},
                      world=data.world, camera=data.camera)


def build_scene(core, data, warn=None):
    """A core Scene holding every mesh once, its instances, materials, lights, world and camera.

    Raises ValueError (the core's InputError) with the core's message on invalid input; with
    `warn` (a callable taking a message), rejected material elements and light or world spectra
    are reported through it and left out instead.
    """
    from .scene_writer import CoreSceneWriter

    return CoreSceneWriter(core, warn).apply(edits_from_scene_data(data))


def world_map_for_tiles(core, data, settings):
    """The world's importance map as a render of `data` with `settings` builds it (the core's
    Scene.world_map: {'key', 'width', 'cells'}), or None where a render builds none (no world
    program, world lighting off, Map Resolution 0) or the scene cannot be built. A farm's export
    writes it beside the scene so that its tiles, given it through core.keep_world_map, do not
    each evaluate the world again (an HDR world: ~2 CPU s per render, docs/FARM.md)."""
    return inputs_for_tiles(core, data, settings).get("world_map")


def inputs_for_tiles(core, data, settings):
    """What a farm's export computes once for all the tiles of a frame, from one build of the
    scene: {'world_map': world_map_for_tiles' map, 'held_images': the core's Scene.held_images
    (every image's MIP levels as the image table holds them, which tiles give to
    core.keep_image_levels so that they never load OpenImageIO for them: its plugin's load is
    ~0.44 CPU s per tile, docs/FARM.md)}, each only where there is one (no world program: no map;
    no images, or an image not held whole: no held images)."""
    if "program" not in data.world or not hasattr(core.Scene, "world_map"):
        return {}
    try:
        scene = build_scene(core, data, warn=lambda message: None)
        inputs = {"world_map": scene.world_map(settings)}
        if hasattr(core.Scene, "held_images"):
            inputs["held_images"] = scene.held_images(settings)
    except ValueError:   # the tiles report the scene's problem themselves
        return {}
    return {name: value for name, value in inputs.items() if value}
