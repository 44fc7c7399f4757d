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


def _without_spectrum(add, desc, what, warn):
    """Adds a light or world; one whose spectrum the core rejects is added with its RGB colour."""
    try:
        add(desc)
    except ValueError as error:
        if warn is None or "spectrum" not in desc:
            raise
        warn(f"{what}: {error}; its RGB colour is used instead")
        add({key: value for key, value in desc.items() if key != "spectrum"})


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
        scene.add_instance(mesh_handles[instance.mesh_key], instance.matrix,
                           materials=slots, object_id=instance.object_id, name=instance.name,
                           terminator_offset=instance.terminator_offset, asset_name=instance.asset_name,
                           motion=instance.motion, motion_pass=instance.motion_pass)
    for index, light in enumerate(data.lights):
        what = f"Light '{light['name']}'" if "name" in light else f"light {index + 1}"
        _without_spectrum(scene.add_light, light, what, warn)
    _without_spectrum(scene.set_world, data.world, "the world", warn)
    scene.set_camera(data.camera)
    return scene
