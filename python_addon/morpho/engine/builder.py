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


def _add_material(core, scene, desc, warn):
    try:
        return scene.add_material(desc)
    except ValueError as error:
        if warn is None:
            raise
        if "program" in desc:
            warn(f"{error}; the material's textures and node inputs are left out")
            desc = _without_program(desc)
            try:
                return scene.add_material(desc)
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
    return scene.add_material(dict(desc, elements=kept))


def _add_emitter(add, desc, what, warn):
    """Adds a light or the world. With `warn`, one whose spectrum the core rejects is added with
    its RGB colour; a light the core rejects otherwise (a NaN-driven matrix or strength, scale 0
    for a sun, spot or area light, a strength beyond what an image holds) is left out, as Cycles
    skips it, and a rejected world is black."""
    try:
        add(desc)
        return
    except ValueError as error:
        if warn is None:
            raise
        message = str(error)
        # The core's message names the light already when the light has a name.
        named = message if message.lower().startswith(what.lower()) else f"{what}: {message}"
        if "spectrum" in desc and "'matrix'" not in message:
            warn(f"{named}; its RGB colour is used instead")
            _add_emitter(add, {key: value for key, value in desc.items() if key != "spectrum"}, what, warn)
        elif what != "the world":
            warn(f"{named}; the light is left out")
        else:
            warn(f"{named}; the world is black instead")
            add({"color": [0.0, 0.0, 0.0]})


def build_scene(core, data, warn=None):
    """A core Scene holding every mesh once, its instances, materials, lights, world and camera.

    Raises ValueError (the core's InputError) with the core's message on invalid input; with
    `warn` (a callable taking a message), rejected material elements and light or world spectra
    are reported through it and left out instead.
    """
    scene = core.Scene()
    material_ids = {key: _add_material(core, scene, desc, warn) for key, desc in data.materials.items()}
    mesh_handles = {}
    for key, mesh in data.meshes.items():
        mesh_handles[key] = scene.add_mesh(
            mesh.name, mesh.vertices, mesh.triangles,
            corner_normals=mesh.corner_normals,
            corner_uvs=mesh.corner_uvs,
            material_indices=mesh.material_indices,
            attributes=mesh.attributes or None,
            texture_space=mesh.texture_space,
            motion_vertices=mesh.motion_vertices,
        )
    for instance in data.instances:
        slots = [-1 if key is None else material_ids[key] for key in instance.material_keys]
        def add(motion, instance=instance, slots=slots):
            scene.add_instance(mesh_handles[instance.mesh_key], instance.matrix,
                               materials=slots, object_id=instance.object_id, name=instance.name,
                               terminator_offset=instance.terminator_offset, asset_name=instance.asset_name,
                               motion=motion, motion_pass=instance.motion_pass)
        try:
            add(instance.motion)
        except ValueError as error:
            # Motion keys the core rejects (NaN or 1e30 from a driver): the object stays, still.
            if instance.motion is None or warn is None:
                raise
            warn(f"Object '{instance.name}': {error}; it is rendered without motion blur")
            add(None)
    for index, light in enumerate(data.lights):
        what = f"Light '{light['name']}'" if "name" in light else f"light {index + 1}"
        _add_emitter(scene.add_light, light, what, warn)
    _add_emitter(scene.set_world, data.world, "the world", warn)
    try:
        scene.set_camera(data.camera)
    except ValueError as error:
        if warn is None or data.camera.get("motion") is None:
            raise
        # Rejected camera motion keys: the camera keeps its frame's matrix, without motion blur.
        still = {k: v for k, v in data.camera.items() if k != "motion"}
        scene.set_camera(still)
        warn(f"The camera's motion blur is left out: {error}")
    return scene
