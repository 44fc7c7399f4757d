"""Morpho's test card: one sphere per thin-film preset of the core
(`morpho_core.thin_film_preset_names()`), each labelled, in front of a ColorChecker chart whose 24
patches are the spectral reflectances CC01-CC24 (Ohta 1997) as spectral diffuse elements, on a
grey floor, under a sun and a dim world with the illuminant's spectrum (D65 or F11), or with
`--world hdr` under an HDR world made here instead (sky_model.py: Preetham's sky and a sun disc
where the sun lamp would be, written as EXR to --texture-dir), which the films reflect; 960 x 640.

The paper's 500 nm and 300 nm gold films are optically bulk gold (docs/THIN_FILM.md); the
dielectric stacks beside them (TiO2/SiO2, MgF2, soap, Morpho-like, jewel-beetle-like) show
interference colours that change with the angle across each sphere.

    BLENDER_USER_SCRIPTS=build/addon blender -b --factory-startup --python blend_scenes/test_card.py \
        -- --output build/scenes/test_card_d65.blend [--illuminant D65|F11] [--world lamp|hdr]
        [--texture-dir DIR] [--samples N] ...
"""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import bmesh  # noqa: E402
import bpy  # noqa: E402
import numpy as np  # noqa: E402

import materials  # noqa: E402
import meshkit as mk  # noqa: E402
import scene_kit as kit  # noqa: E402
import sky_model  # noqa: E402
import spectral_materials  # noqa: E402

ILLUMINANTS = ("D65", "F11")
WORLDS = ("lamp", "hdr")
SUN_DIRECTION, SUN_STRENGTH = (-0.35, -0.8, 0.9), 3.0
SPHERE_RADIUS, SPHERE_SPACING = 0.42, 1.02
PATCH, GAP = 0.55, 0.08           # ColorChecker patch size and gap (its 4 x 6 layout)


def _add_illuminant_option(parser):
    parser.add_argument("--illuminant", choices=ILLUMINANTS, default="D65",
                        help="spectrum of the sun and the world (default D65)")
    parser.add_argument("--world", choices=WORLDS, default="lamp",
                        help="lamp: the sun lamp and a dim world of the illuminant's spectrum "
                        "(default); hdr: an HDR sky with the sun in it (RGB, no illuminant)")


def _label(into, text, location, material, size):
    """The text as a mesh lying on the floor: Blender's text tessellation leaves zero-area
    triangles (glyph outlines with collinear points), which are deleted here so that the render
    reports nothing."""
    curve = bpy.data.curves.new(f"Label {text}", "FONT")
    curve.body = text
    curve.size = size
    curve.align_x = "CENTER"
    font = bpy.data.objects.new(f"Label {text}", curve)
    bpy.context.scene.collection.objects.link(font)
    depsgraph = bpy.context.evaluated_depsgraph_get()
    mesh = bpy.data.meshes.new_from_object(font.evaluated_get(depsgraph))
    bpy.data.objects.remove(font)
    bpy.data.curves.remove(curve)
    bm = bmesh.new()
    bm.from_mesh(mesh)
    bmesh.ops.triangulate(bm, faces=bm.faces)
    slivers = [face for face in bm.faces if face.calc_area() < 1e-10]   # collinear corners
    bmesh.ops.delete(bm, geom=slivers, context="FACES_ONLY")
    bm.to_mesh(mesh)
    bm.free()
    mesh.materials.append(material)
    obj = bpy.data.objects.new(f"Label {text}", mesh)
    obj.location = location
    obj.rotation_euler = (np.radians(50.0), 0.0, 0.0)      # leaning up towards the camera
    into.objects.link(obj)
    return obj


def spheres(scene, presets, label_material):
    """One mirror-smooth sphere per preset in a row, each with its name on the floor."""
    into = kit.collection(scene, "Films")
    for k, preset in enumerate(presets):
        x = (k - (len(presets) - 1) / 2) * SPHERE_SPACING
        polygons = mk.Polygons()
        mk.superellipsoid(polygons, (SPHERE_RADIUS,) * 3, 40, 64,
                          matrix=mk.matrix_from(translation=(x, 0.0, SPHERE_RADIUS)))
        kit.mesh_object(f"Film {preset}", polygons, [spectral_materials.film_sphere(preset)], into)
        words = preset.split("_")
        for line, text in enumerate((" ".join(words[:2]), " ".join(words[2:]))):
            if text:
                _label(into, text, (x, -SPHERE_RADIUS - 0.2, 0.16 - 0.11 * line),
                       label_material, 0.12)


def colorchecker(scene):
    """The chart on a black board standing behind the spheres, leaning back 12 degrees, its
    patches above the spheres as the camera sees them; patch CC01 top left."""
    into = kit.collection(scene, "ColorChecker")
    stand = 1.0                       # board below the patches
    width, height = 6 * PATCH + 7 * GAP, stand + 4 * PATCH + 5 * GAP
    lean = np.radians(12.0)
    placement = mk.matrix_from(mk.euler_matrix(x=np.pi / 2 - lean), (0.0, 1.5, 0.02))
    board = mk.Polygons()
    corners = np.array([[-width / 2, 0, 0], [width / 2, 0, 0], [width / 2, height, 0],
                        [-width / 2, height, 0]])
    # The chart's face is +Z in chart space (towards the camera after the placement).
    board.add(mk.apply(placement, corners + [0.0, 0.0, -0.004]), [[0, 1, 2, 3]])
    kit.mesh_object("ColorChecker board", board, [materials.diffuse("Chart board", (0.02,) * 3)],
                    into, smooth=False)
    for index in range(1, 25):
        row, column = divmod(index - 1, 6)
        x0 = -width / 2 + GAP + column * (PATCH + GAP)
        y0 = height - GAP - PATCH - row * (PATCH + GAP)
        patch = mk.Polygons()
        square = np.array([[x0, y0, 0], [x0 + PATCH, y0, 0], [x0 + PATCH, y0 + PATCH, 0],
                           [x0, y0 + PATCH, 0]])
        patch.add(mk.apply(placement, square), [[0, 1, 2, 3]])
        kit.mesh_object(f"CC{index:02d}", patch, [spectral_materials.colorchecker_patch(index)],
                        into, smooth=False)


def build(args):
    spectral_materials.require_morpho_nodes()
    scene = kit.empty_scene()
    presets = list(kit.core().thin_film_preset_names())
    floor = mk.Polygons()
    floor.add([[-40, -40, 0], [40, -40, 0], [40, 40, 0], [-40, 40, 0]], [[0, 1, 2, 3]])
    kit.mesh_object("Floor", floor, [materials.ground()], kit.collection(scene, "Floor"),
                    smooth=False)
    spheres(scene, presets, materials.diffuse("Label", (0.8, 0.8, 0.8)))
    colorchecker(scene)
    kit.camera(scene, (0.0, -8.6, 3.4), (0.0, 0.5, 1.45), 35.0)
    if args.world == "hdr":
        sky = sky_model.Sky(sun_direction=SUN_DIRECTION, sun_irradiance=SUN_STRENGTH)
        path = os.path.join(kit.texture_dir(args), "sky_test_card.exr")
        kit.hdr_world(scene, kit.image_file("Sky test card", sky_model.equirectangular(sky), path))
    else:
        kit.sun(scene, SUN_DIRECTION, SUN_STRENGTH, args.illuminant)
        world = kit.sky(scene, (1.0, 1.0, 1.0), 0.35)
        spectral_materials.world_spectrum(world, args.illuminant)
    kit.render_settings(scene, args, 960, 640)
    if args.world == "lamp" and args.illuminant.startswith("F"):
        # A fluorescent lamp's emission lines: Sun et al.'s composite spectra keep them as
        # spikes, where 16 uniform bins smear them (ColorChecker errors of up to ~10 %).
        scene.morpho.representation = "composite"
    label = "HDR sky" if args.world == "hdr" else args.illuminant
    scene["morpho_figure"] = f"Test card ({label})"
    scene["morpho_film_presets"] = presets
    counts = kit.report_triangles(scene, f"test card {label}")
    return counts


def main(argv=None):
    return kit.run_script(build, __doc__, 16, _add_illuminant_option, argv)


if __name__ == "__main__":
    main()
