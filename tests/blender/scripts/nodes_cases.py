"""Inside Blender: Morpho's nodes and spectral lights in one process.

- builds a file with every Morpho node, spectral lights and world; saves it; reloads it with
  the add-on; opens it with the add-on disabled and saves it again; re-enables the add-on and
  reloads: records the nodes' values and links at each step;
- edits a film's layers through the operators; checks the nodes' poll;
- renders Morpho materials through Cycles;
- renders with Morpho: a thin film under a D65 sun (for comparison with the core driven
  directly), a smooth dielectric film on glass under a D65 world at two thicknesses (120 nm and
  ten times that, with a spectral EXR), and bad inputs (each case's output between "@@case" and
  "@@end" lines).

Writes <out>/results.json and <out>/<case>.npy (images read back from EXR, row 0 = top).
Usage: blender -b --factory-startup --python nodes_cases.py -- <out_dir>
"""

import math
import os
import sys

import bpy
import numpy as np

sys.path.insert(0, os.path.dirname(__file__))
import kit  # noqa: E402
import morpho_kit  # noqa: E402


def node_state():
    """Every Morpho node's values and every link, per material / light / world tree."""
    from morpho.export.blender_props import plain_from_rna

    # Datablocks without users are not saved: leave them out.
    trees = [(f"material:{m.name}", m.node_tree) for m in bpy.data.materials if m.node_tree and m.users]
    trees += [(f"light:{l.name}", l.node_tree) for l in bpy.data.lights if l.node_tree and l.users]
    trees += [(f"world:{w.name}", w.node_tree) for w in bpy.data.worlds if w.node_tree and w.users]
    state = {}
    for owner, tree in trees:
        nodes = {}
        for node in tree.nodes:
            if node.bl_idname.startswith("Morpho"):
                nodes[node.name] = {"type": node.bl_idname, "properties": plain_from_rna(node),
                                    "inputs": {s.identifier: list(s.default_value) if hasattr(s.default_value, "__len__")
                                               else s.default_value for s in node.inputs if hasattr(s, "default_value")}}
        links = sorted([l.from_node.name, l.from_socket.identifier, l.to_node.name, l.to_socket.identifier]
                       for l in tree.links)
        state[owner] = {"nodes": nodes, "links": links}
    state["light_settings"] = {l.name: plain_from_rna(l.morpho) for l in bpy.data.lights if l.users}
    state["world_settings"] = {w.name: plain_from_rna(w.morpho) for w in bpy.data.worlds if w.users}
    return state


def raw_state():
    """What survives without the add-on: node counts, links, stored ID properties."""
    state = {}
    for material in bpy.data.materials:
        if material.node_tree is None:
            continue
        tree = material.node_tree
        state[material.name] = {"nodes": len(tree.nodes), "links": len(tree.links),
                                "stored": sorted(k for n in tree.nodes for k in n.keys())}
    state["light_keys"] = sorted(k for l in bpy.data.lights for k in l.keys())
    return state


def build_file(path):
    scene = kit.reset_startup_scene(32, 24)
    gold = morpho_kit.film_material("GoldBug")
    tree = gold.node_tree
    film = tree.nodes["Thin Film"]
    film.add_layer("CONSTANT", 120.0, n=1.38, k=0.01)
    film.inputs["Thickness Scale"].default_value = 0.8
    spectrum = tree.nodes.new("MorphoNodeSpectrum")
    spectrum.spectrum.source = "COMPOSITE"
    spectrum.spectrum.fourier = (0.5, 0.1, -0.05, 0.0, 0.0, 0.0, 0.0, 0.02)
    spectrum.spectrum.add_spike(546.1, 2.5)
    spectrum.spectrum.add_spike(611.0, 1.0)
    metal = tree.nodes.new("MorphoNodeConductor")
    metal.material = "CONSTANT"
    metal.n, metal.k = 0.3, 4.2
    metal.inputs["Roughness"].default_value = 0.35
    reflectance = tree.nodes.new("MorphoNodeSpectrum")
    reflectance.spectrum.source = "REFLECTANCE"
    reflectance.spectrum.reflectance = "TCS14"
    tree.links.new(reflectance.outputs["Spectrum"], tree.nodes["Morpho Material"].inputs["Reflectance"])

    kit.add_camera(scene)
    kit.add_object(scene, "Bug", kit.sphere_mesh("BugMesh", 1.0), (0.0, 0.0, 1.0), material=gold)
    sun = morpho_kit.spectrum_sun(scene, "F11")
    lamp = kit.add_light(scene, "POINT", (2.0, -2.0, 3.0), name="Lamp", energy=200.0)
    lamp.data.use_nodes = True
    lamp_tree = lamp.data.node_tree
    lamp_spectrum = lamp_tree.nodes.new("MorphoNodeSpectrum")
    lamp_spectrum.spectrum.source = "BLACKBODY"
    lamp_spectrum.spectrum.temperature = 2700.0
    lamp_tree.links.new(lamp_spectrum.outputs["Spectrum"], lamp_tree.nodes["Emission"].inputs["Color"])
    world = kit.world_color(scene, (0.05, 0.05, 0.05))
    world.morpho.color_source = "SPECTRUM"
    world.morpho.spectrum.source = "DAYLIGHT"
    world.morpho.spectrum.cct = 7500.0
    world.use_fake_user = True
    sun.data.use_fake_user = True
    bpy.ops.wm.save_as_mainfile(filepath=path)


def round_trip(out_dir):
    """Saves and reloads with the add-on. Opening without it is the test's second Blender
    (the "raw" mode below): disabling the add-on inside this process and loading the file
    crashes Blender 3.4 for a Spectrum node in a light tree, which a fresh Blender does not."""
    first = os.path.join(out_dir, "nodes.blend")
    build_file(first)
    results = {"saved": node_state()}
    bpy.ops.wm.open_mainfile(filepath=first, load_ui=False)
    results["reloaded"] = node_state()
    return results


def operator_edits():
    material = morpho_kit.film_material("Edits", preset="tio2_sio2_quarter_wave")
    film = material.node_tree.nodes["Thin Film"]
    steps = {"preset": [(l.material, round(l.thickness_nm, 2)) for l in film.layers]}
    with bpy.context.temp_override(morpho_film=film):
        film.ui_layer_index = 1
        bpy.ops.morpho.film_layer_add()
        steps["added"] = (len(film.layers), film.ui_layer_index, film.layers[2].material)
        bpy.ops.morpho.film_layer_move(direction="UP")
        bpy.ops.morpho.film_layer_move(direction="UP")
        steps["moved"] = film.ui_layer_index
        bpy.ops.morpho.film_layer_remove()
        steps["removed"] = len(film.layers)
        bpy.ops.morpho.film_preset(preset="soap_film_400nm")
        steps["soap"] = [(l.material, l.thickness_nm) for l in film.layers] + [film.substrate, film.substrate_n]
        for _ in range(256 - len(film.layers)):
            film.add_layer()
        steps["full_add"] = sorted(bpy.ops.morpho.film_layer_add())
    settings = material.node_tree.nodes.new("MorphoNodeSpectrum").spectrum
    with bpy.context.temp_override(morpho_spectrum=settings):
        bpy.ops.morpho.spike_add()
        bpy.ops.morpho.spike_add()
        bpy.ops.morpho.spike_remove()
        steps["spikes"] = [s.wavelength_nm for s in settings.spikes]
    geometry = bpy.data.node_groups.new("Geo", "GeometryNodeTree")
    compositor = bpy.data.node_groups.new("Comp", "CompositorNodeTree")
    from morpho.nodes.thin_film import MorphoNodeThinFilm
    steps["poll"] = [MorphoNodeThinFilm.poll(material.node_tree), MorphoNodeThinFilm.poll(geometry),
                     MorphoNodeThinFilm.poll(compositor)]
    from morpho.nodes import preview
    image, error = preview.spectrum_preview({"kind": "illuminant", "name": "D65"})
    steps["preview"] = [list(image.image_size), error,
                        float(np.array(image.image_pixels_float[:]).reshape(-1, 4)[:, :3].std())]
    return steps


def render_case(name, scene, out_dir, results):
    print(f"@@case {name}", flush=True)
    path = os.path.join(out_dir, f"{name}.exr")
    error = kit.render_exr(scene, path)
    results[name] = {"error": error}
    if error is None:
        np.save(os.path.join(out_dir, f"{name}.npy"), kit.load_pixels(path))
    print(f"@@end {name}", flush=True)


def film_scene(name, material, engine="MORPHO"):
    scene = kit.new_scene(name, 16, 16, engine)
    morpho_kit.top_down_scene(scene, material)
    sun = morpho_kit.spectrum_sun(scene, "D65", energy=3.0)
    sun.rotation_euler = (0.4, 0.0, 0.0)
    scene.morpho.samples = 4
    return scene


FILM_ON_GLASS_NM = {"film_glass_120": 120.0, "film_glass_1200": 1200.0}


def film_on_glass_scene(name, thickness_nm, out_dir):
    """A smooth n = 2 film on glass (n = 1.5) seen at normal incidence under a uniform D65 world:
    every pixel is R(0 deg, l) x D65(l); 32 bins, and the per-pixel spectrum as a spectral EXR."""
    scene = kit.new_scene(name, 8, 8)
    morpho_kit.top_down_scene(scene, morpho_kit.single_film_material(f"Film{name}", thickness_nm), size=8)
    morpho_kit.spectrum_world(scene, "D65")
    scene.morpho.samples = 1
    scene.morpho.spectral_samples = 32
    scene.morpho.spectral_exr = os.path.join(out_dir, f"{name}_spectral_#")
    scene.frame_current = 1
    return scene


# A 4 x 4 linear texture (bottom-up rows, as Blender stores them) for the linked Spectrum case.
SPECTRUM_TEXELS = [(0.9, 0.1, 0.05), (0.05, 0.6, 0.2), (0.1, 0.2, 0.85), (0.7, 0.65, 0.2),
                   (0.3, 0.8, 0.9), (0.85, 0.4, 0.6), (0.2, 0.25, 0.3), (0.6, 0.1, 0.7),
                   (0.45, 0.9, 0.1), (0.15, 0.05, 0.4), (0.95, 0.8, 0.5), (0.3, 0.5, 0.1),
                   (0.05, 0.35, 0.6), (0.75, 0.3, 0.15), (0.5, 0.55, 0.95), (0.25, 0.7, 0.45)]


def spectrum_texture_scene(name):
    """Image Texture (Closest) -> Spectrum node (From RGB, its Color linked) -> Diffuse on the
    top-down plane under a white sun of irradiance pi straight above: each pixel is its texel's
    colour upsampled per hit, 2 x 2 pixels per texel."""
    image = bpy.data.images.new(f"{name}Texels", 4, 4, float_buffer=True)
    image.colorspace_settings.name = "Linear"
    image.pixels.foreach_set([v for rgb in SPECTRUM_TEXELS for v in (*rgb, 1.0)])
    image.pack()
    material = bpy.data.materials.new(name)
    material.use_nodes = True
    tree = material.node_tree
    tree.nodes.clear()
    output = tree.nodes.new("ShaderNodeOutputMaterial")
    texture = tree.nodes.new("ShaderNodeTexImage")
    texture.image, texture.interpolation = image, "Closest"
    spectrum = tree.nodes.new("MorphoNodeSpectrum")
    spectrum.spectrum.source = "RGB"
    diffuse = tree.nodes.new("ShaderNodeBsdfDiffuse")
    tree.links.new(texture.outputs["Color"], spectrum.inputs["Color"])
    tree.links.new(spectrum.outputs["Spectrum"], diffuse.inputs["Color"])
    tree.links.new(diffuse.outputs["BSDF"], output.inputs["Surface"])
    scene = kit.new_scene(name, 8, 8)
    morpho_kit.top_down_scene(scene, material, size=8)
    kit.world_color(scene, (0.0, 0.0, 0.0))
    kit.add_light(scene, "SUN", (0.0, 0.0, 10.0), name=f"{name}Sun", energy=math.pi, angle=0.0)
    scene.morpho.samples = 4
    scene.morpho.spectral_samples = 40
    return scene


def bad_inputs(scene_name, material_edit):
    material = morpho_kit.film_material(f"Bad{scene_name}")
    material_edit(material.node_tree)
    return film_scene(scene_name, material)


def missing_csv(tree):
    spectrum = tree.nodes.new("MorphoNodeSpectrum")
    spectrum.spectrum.source = "CSV"
    spectrum.spectrum.csv_path = "//no_such_file.csv"
    tree.links.new(spectrum.outputs["Spectrum"], tree.nodes["Morpho Material"].inputs["Reflectance"])


def malformed_csv(out_dir):
    path = os.path.join(out_dir, "malformed.csv")
    with open(path, "w") as stream:
        stream.write("wavelength,value\n400,0.5\nfour hundred and ten,0.6\n")

    def edit(tree):
        missing_csv(tree)
        tree.nodes["Spectrum"].spectrum.csv_path = path
    return edit


def bad_layers(tree):
    film = tree.nodes["Thin Film"]
    film.add_layer("SiO2", 0.0)
    film.layers.add()["thickness_nm"] = -50.0        # as a script or old file can store it
    film.inputs["Thickness Scale"].default_value = -1.0


def thousand_layers(tree):
    film = tree.nodes["Thin Film"]
    for _ in range(1000):
        film.layers.add().thickness_nm = 80.0


def unconnected(tree):
    for link in list(tree.links):
        if link.to_node.name == "Morpho Material":
            tree.links.remove(link)


def morpho_renders(out_dir):
    results = {}
    render_case("film_d65", film_scene("film_d65", morpho_kit.film_material("FilmD65")), out_dir, results)
    for name, thickness_nm in FILM_ON_GLASS_NM.items():
        render_case(name, film_on_glass_scene(name, thickness_nm, out_dir), out_dir, results)
    rgb_plane = kit.diffuse_material("PlainGrey", (0.5, 0.5, 0.5))
    render_case("plain_rgb", film_scene("plain_rgb", rgb_plane), out_dir, results)
    render_case("spectrum_texture", spectrum_texture_scene("spectrum_texture"), out_dir, results)
    results["spectrum_texture"]["texels"] = SPECTRUM_TEXELS
    for name, edit in (("missing_csv", missing_csv), ("malformed_csv", malformed_csv(out_dir)),
                       ("bad_layers", bad_layers), ("thousand_layers", thousand_layers),
                       ("unconnected", unconnected)):
        render_case(name, bad_inputs(name, edit), out_dir, results)
    return results


def cycles_render(out_dir):
    material = morpho_kit.film_material("ForCycles")
    scene = film_scene("cycles", material)
    kit.configure_cycles(scene, samples=4)
    results = {}
    render_case("cycles", scene, out_dir, results)
    return results["cycles"]


def main():
    args = kit.script_args()
    out_dir = args[0]
    if args[1:2] == ["raw"]:          # without the add-on: what the file keeps, then save it again
        bpy.ops.wm.open_mainfile(filepath=args[2], load_ui=False)
        kit.write_json(os.path.join(out_dir, "results.json"), raw_state())
        bpy.ops.wm.save_as_mainfile(filepath=args[3])
        return
    kit.enable_morpho()
    if args[1:2] == ["state"]:        # with the add-on: the nodes' values and links of a file
        bpy.ops.wm.open_mainfile(filepath=args[2], load_ui=False)
        kit.write_json(os.path.join(out_dir, "results.json"), node_state())
        return
    results = {"round_trip": round_trip(out_dir)}
    kit.reset_startup_scene()
    results["operators"] = operator_edits()
    results["cycles"] = cycles_render(out_dir)
    results["renders"] = morpho_renders(out_dir)
    kit.write_json(os.path.join(out_dir, "results.json"), results)


main()
