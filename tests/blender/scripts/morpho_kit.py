"""Inside Blender: Morpho node materials and spectral lights for the node suites, built through
the node API docs/BLENDER.md ("Authoring") documents."""

import bpy

import kit


def morpho_film_material(name, roughness=0.3, base=None):
    """Morpho Material: a Thin Film node (returned, for its layers to be set) into Spectral and,
    with an RGB `base`, a Diffuse BSDF into Shader. Returns (material, film node)."""
    material = bpy.data.materials.new(name)
    material.use_nodes = True
    material.use_fake_user = True
    nodes, links = material.node_tree.nodes, material.node_tree.links
    nodes.clear()
    output = nodes.new("ShaderNodeOutputMaterial")
    morpho = nodes.new("MorphoNodeMaterial")
    film = nodes.new("MorphoNodeThinFilm")
    film.inputs["Roughness"].default_value = roughness
    if base is not None:
        diffuse = nodes.new("ShaderNodeBsdfDiffuse")
        diffuse.inputs["Color"].default_value = (*base, 1.0)
        diffuse.inputs["Roughness"].default_value = 0.0
        links.new(diffuse.outputs["BSDF"], morpho.inputs["Shader"])
    links.new(film.outputs["BSDF"], morpho.inputs["Spectral"])
    links.new(morpho.outputs["Shader"], output.inputs["Surface"])
    return material, film


def film_material(name, preset="gold_500nm_on_copper", roughness=0.3, base=(0.04, 0.03, 0.02)):
    """Morpho Material = Diffuse (RGB base) + Thin Film (the paper's gold on copper)."""
    material, film = morpho_film_material(name, roughness, base)
    film.load_preset(preset)
    return material


def single_film_material(name, thickness_nm, n=2.0, substrate_n=1.5, roughness=0.0):
    """Morpho Material whose only element is a Thin Film node: one layer of constant index n on
    a constant-index substrate (a dielectric film on glass), smooth by default."""
    material, film = morpho_film_material(name, roughness)
    film.clear_layers()
    film.add_layer("CONSTANT", thickness_nm, n=n, k=0.0)
    film.substrate = "CONSTANT"
    film.substrate_n, film.substrate_k, film.ambient_n = substrate_n, 0.0, 1.0
    return material


def spectrum_world(scene, illuminant="D65", strength=1.0):
    """A uniform world of the illuminant's spectrum (Color Source Spectrum; white colour, so its
    luminance is the strength)."""
    world = kit.world_color(scene, (1.0, 1.0, 1.0), strength)
    world.morpho.color_source = "SPECTRUM"
    world.morpho.spectrum.source = "ILLUMINANT"
    world.morpho.spectrum.illuminant = illuminant
    return world


def spectrum_sun(scene, illuminant="D65", energy=3.0, location=(0.0, 0.0, 10.0), target=(0.0, 0.0, 0.0),
                 angle=0.0):
    sun = kit.add_light(scene, "SUN", location, target, name=f"Sun{illuminant}", energy=energy, angle=angle)
    sun.data.morpho.color_source = "SPECTRUM"
    sun.data.morpho.spectrum.source = "ILLUMINANT"
    sun.data.morpho.spectrum.illuminant = illuminant
    return sun


def top_down_scene(scene, material, size=16):
    """A 2 x 2 plane at the origin filling an orthographic camera that looks down from z = 3."""
    scene.render.resolution_x = scene.render.resolution_y = size
    camera = kit.add_camera(scene, (0.0, 0.0, 3.0), (0.0, 0.0, 0.0), type="ORTHO", ortho_scale=2.0)
    camera.rotation_euler = (0.0, 0.0, 0.0)
    kit.add_object(scene, "Plane", kit.plane_mesh("FilmPlane", 2.0), material=material)
    return camera
