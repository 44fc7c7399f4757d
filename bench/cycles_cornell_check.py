"""A Cornell box (Diffuse BSDF walls, a Glossy GGX sphere, an area light, an emissive panel) in
Cycles and in Morpho's path integrator at 8 bounces, light threshold 0, clamps 0, filter glossy
0, 1024 samples, 64 x 64; per-block mean comparison afterwards (never a CI test; the Blender side
of issue 10 builds the full comparison scenes and `make bench-gi`).

    BLENDER_USER_SCRIPTS=build/addon blender -b --factory-startup --python bench/cycles_cornell_check.py -- OUT_DIR
    /usr/bin/python3 bench/cycles_cornell_check.py --compare OUT_DIR
"""
import math, os, sys
import numpy as np

if "--compare" not in sys.argv:
    import bpy
ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "tests", "blender"))
sys.path.insert(0, os.path.join(ROOT, "tests", "blender", "scripts"))

if "--compare" in sys.argv:
    import parity_checks
    out = sys.argv[sys.argv.index("--compare") + 1]
    cycles, morpho = (np.load(os.path.join(out, f"box_{e}.npy")) for e in ("cycles", "morpho"))
    reference, test = parity_checks.block_means(cycles, (4, 4)), parity_checks.block_means(morpho, (4, 4))
    relative = np.abs(test - reference) / np.maximum(reference, 1e-6)
    print("image means: Cycles", cycles[..., :3].mean((0, 1)), "Morpho", morpho[..., :3].mean((0, 1)))
    print("per-block relative difference: p50 %.4f p90 %.4f max %.4f" % tuple(np.percentile(relative, [50, 90, 100])))
    sys.exit(0)

import kit  # noqa: E402


def build_box(width, height, sphere_segments=64, sphere_rings=32):
    """The Cornell box in Blender data (tests/python/render_scenes.box_room's walls, sphere, area
    light, panel and camera); the scene, its engine not yet chosen."""
    kit.enable_morpho()
    scene = kit.new_scene("box", width, height)

    def wall(name, size, loc, rot, color):
        o = kit.add_object(scene, name, kit.plane_mesh(name, size), loc, material=kit.diffuse_material(name + "M", color))
        o.rotation_euler = rot
        return o

    wall("floor", 2.0, (0, 0, 0), (0, 0, 0), (0.73, 0.73, 0.73))
    wall("ceiling", 2.0, (0, 0, 2), (math.pi, 0, 0), (0.73, 0.73, 0.73))
    wall("back", 2.0, (0, 1, 1), (math.pi / 2, 0, 0), (0.73, 0.73, 0.73))
    wall("left", 2.0, (-1, 0, 1), (0, math.pi / 2, 0), (0.65, 0.05, 0.05))
    wall("right", 2.0, (1, 0, 1), (0, -math.pi / 2, 0), (0.12, 0.45, 0.15))
    ball = kit.add_object(scene, "Ball", kit.sphere_mesh("Ball", 0.4, sphere_segments, sphere_rings), (0.35, 0.2, 0.4))
    glossy = bpy.data.materials.new("GlossyBall"); glossy.use_nodes = True
    nt = glossy.node_tree; nt.nodes.clear()
    g = nt.nodes.new("ShaderNodeBsdfGlossy"); g.distribution = "GGX"; g.inputs["Roughness"].default_value = 0.3
    g.inputs["Color"].default_value = (0.9, 0.9, 0.9, 1)
    o = nt.nodes.new("ShaderNodeOutputMaterial"); nt.links.new(g.outputs[0], o.inputs["Surface"])
    ball.data.materials.append(glossy)
    panel = kit.add_object(scene, "Panel", kit.plane_mesh("Panel", 0.4), (-0.6, 0.99, 0.9))
    panel.rotation_euler = (math.pi / 2, 0, 0)
    em = bpy.data.materials.new("PanelEm"); em.use_nodes = True
    nt = em.node_tree; nt.nodes.clear()
    e = nt.nodes.new("ShaderNodeEmission"); e.inputs["Color"].default_value = (1.0, 0.85, 0.6, 1); e.inputs["Strength"].default_value = 2.0
    o = nt.nodes.new("ShaderNodeOutputMaterial"); nt.links.new(e.outputs[0], o.inputs["Surface"])
    panel.data.materials.append(em)
    kit.add_light(scene, "AREA", (0, 0, 1.98), (0, 0, 0), energy=60.0, size=0.5)
    kit.world_color(scene, (0, 0, 0), 1.0)
    kit.add_camera(scene, (0, -3.4, 1.0), (0, 0, 1.0), lens=35.0)
    return scene


if __name__ == "__main__":  # (imported by bench/cycles_embree_share.py for build_box)
    out = sys.argv[sys.argv.index("--") + 1]
    scene = build_box(64, 64)
    for engine in ("cycles", "morpho"):
        if engine == "cycles":
            kit.configure_cycles(scene, samples=1024, max_bounces=8)
            c = scene.cycles
            c.diffuse_bounces = c.glossy_bounces = c.transmission_bounces = 8
            c.light_sampling_threshold = 0.0; c.blur_glossy = 0.0; c.sample_clamp_indirect = 0.0
        else:
            scene.render.engine = "MORPHO"
            m = scene.morpho
            m.samples = 1024; m.max_bounces = 8; m.diffuse_bounces = 8; m.glossy_bounces = 8; m.transmission_bounces = 8
            m.sample_clamp_indirect = 0.0
        path = os.path.join(out, f"box_{engine}.exr")
        print("@@", engine, kit.render_exr(scene, path), flush=True)
        np.save(os.path.join(out, f"box_{engine}.npy"), kit.load_pixels(path))
