"""Small scenes built directly through morpho_core.Scene, shared by the render tests."""
import numpy as np

import morpho_core


def translation(x=0.0, y=0.0, z=0.0):
    m = np.eye(4)
    m[:3, 3] = (x, y, z)
    return m


def rotation_x(angle):
    m = np.eye(4)
    c, s = np.cos(angle), np.sin(angle)
    m[1:3, 1:3] = [[c, -s], [s, c]]
    return m


def quad_arrays(half=10.0, z=0.0, padded=True):
    """A square in the z plane facing +Z, as (vertices, triangles). With padded=True the vertex
    array is a view into one row more, so Embree can share it without a copy."""
    storage = np.zeros((5 if padded else 4, 3), np.float32)
    storage[:4] = [(-half, -half, z), (half, -half, z), (half, half, z), (-half, half, z)]
    vertices = storage[:4] if padded else storage
    triangles = np.array([[0, 1, 2], [0, 2, 3]], np.uint32)
    return vertices, triangles


def top_down_camera(height=3.0, size=16, scale=1.0):
    return {"type": "ORTHO", "matrix": translation(0, 0, height), "ortho_scale": scale,
            "resolution_x": size, "resolution_y": size, "clip_start": 0.01, "clip_end": 100.0}


def lambert_plane_scene(albedo=0.6, half=10.0):
    scene = morpho_core.Scene()
    vertices, triangles = quad_arrays(half)
    mesh = scene.add_mesh("plane", vertices, triangles)
    mat = scene.add_material({"name": "Lambert", "elements": [{"type": "diffuse", "color": [albedo] * 3}]})
    scene.add_instance(mesh, np.eye(4), [mat], object_id=1)
    scene.set_world({"color": [0, 0, 0], "strength": 1.0})
    scene.set_camera(top_down_camera())
    return scene


def centre(image, channel=0):
    h, w = image.shape[:2]
    return float(image[h // 2, w // 2, channel])


def uv_sphere(radius=1.0, rings=24, segments=48, centre=(0.0, 0.0, 0.0)):
    """A UV sphere with smooth per-corner normals: (vertices, triangles, corner_normals)."""
    theta = np.linspace(0, np.pi, rings + 1)
    phi = np.linspace(0, 2 * np.pi, segments + 1)
    t, p = np.meshgrid(theta, phi, indexing="ij")
    unit = np.stack([np.sin(t) * np.cos(p), np.sin(t) * np.sin(p), np.cos(t)], -1).reshape(-1, 3)
    idx = np.arange((rings + 1) * (segments + 1)).reshape(rings + 1, segments + 1)
    a, b, c, d = idx[:-1, :-1].ravel(), idx[1:, :-1].ravel(), idx[1:, 1:].ravel(), idx[:-1, 1:].ravel()
    tris = np.concatenate([np.stack([a, b, c], -1), np.stack([a, c, d], -1)])
    v0, v1, v2 = unit[tris[:, 0]], unit[tris[:, 1]], unit[tris[:, 2]]
    keep = np.linalg.norm(np.cross(v1 - v0, v2 - v0), axis=1) > 1e-12  # drop the pole slivers
    tris = tris[keep].astype(np.uint32)
    vertices = (unit * radius + np.asarray(centre)).astype(np.float32)
    normals = unit[tris.reshape(-1)].astype(np.float32)
    return vertices, tris, normals


def gold_bug_scene(width=48, height=48, shell=None, ground=None, sun_spectrum=None, world=None):
    """A small stand-in for the paper's Fig. 1: a beetle-like sphere with a dark RGB diffuse base,
    the 500 nm gold-on-copper film and an RGB highlight, on an RGB ground, lit by a D65 sun."""
    scene = morpho_core.Scene()
    gv, gt = quad_arrays(half=4.0, z=-1.0)
    ground_mat = scene.add_material(ground or {"name": "Ground", "elements": [{"type": "diffuse", "color": [0.25, 0.5, 0.2]}]})
    scene.add_instance(scene.add_mesh("ground", gv, gt), np.eye(4), [ground_mat], object_id=1)
    sv, st, sn = uv_sphere(1.0, 20, 40)
    shell_mat = scene.add_material(shell or {"name": "Shell", "elements": [
        {"type": "diffuse", "color": [0.04, 0.03, 0.02]},
        {"type": "thin_film", "preset": "gold_500nm_on_copper", "roughness": 0.25},
        {"type": "glossy", "color": [1, 1, 1], "roughness": 0.1, "fresnel": "dielectric", "ior": 1.5},
    ]})
    scene.add_instance(scene.add_mesh("bug", sv, st, corner_normals=sn), np.eye(4), [shell_mat], object_id=2)
    scene.add_light({"type": "SUN", "matrix": rotation_x(0.5), "strength": 3.0,
                     "spectrum": sun_spectrum or {"kind": "illuminant", "name": "D65"}})
    scene.set_world(world or {"color": [0.15, 0.2, 0.3], "strength": 1.0})
    camera = rotation_x(1.1)
    camera[:3, 3] = (0.0, -4.2, 2.4)
    scene.set_camera({"type": "PERSP", "matrix": camera, "lens": 40.0, "resolution_x": width, "resolution_y": height})
    return scene


def box_room(size=64, glossy_sphere=True, emissive_panel=True):
    """A Cornell-style room (Diffuse walls: red left, green right, white others), a sphere (GGX
    glossy or diffuse), a square area light under the ceiling and optionally an emissive panel on
    the back wall; the camera looks in through the open front."""
    scene = morpho_core.Scene()

    def quad(name, corners, material):
        v = np.zeros((5, 3), np.float32)
        v[:4] = corners
        scene.add_instance(scene.add_mesh(name, v[:4], np.array([[0, 1, 2], [0, 2, 3]], np.uint32)), np.eye(4), [material])

    def diffuse(rgb):
        return scene.add_material({"elements": [{"type": "diffuse", "color": list(rgb)}]})

    white, red, green = diffuse((0.73, 0.73, 0.73)), diffuse((0.65, 0.05, 0.05)), diffuse((0.12, 0.45, 0.15))
    quad("floor", [(-1, -1, 0), (1, -1, 0), (1, 1, 0), (-1, 1, 0)], white)
    quad("ceiling", [(-1, -1, 2), (-1, 1, 2), (1, 1, 2), (1, -1, 2)], white)
    quad("back", [(-1, 1, 0), (1, 1, 0), (1, 1, 2), (-1, 1, 2)], white)
    quad("left", [(-1, -1, 0), (-1, 1, 0), (-1, 1, 2), (-1, -1, 2)], red)
    quad("right", [(1, -1, 0), (1, -1, 2), (1, 1, 2), (1, 1, 0)], green)
    sv, st, sn = uv_sphere(0.4, 24, 48, centre=(0.35, 0.2, 0.4))
    sphere = scene.add_material({"elements": [{"type": "glossy", "color": [0.9, 0.9, 0.9], "roughness": 0.3,
                                               "fresnel": "none"}]} if glossy_sphere else
                                {"elements": [{"type": "diffuse", "color": [0.7, 0.7, 0.7]}]})
    scene.add_instance(scene.add_mesh("sphere", sv, st, corner_normals=sn), np.eye(4), [sphere])
    scene.add_light({"type": "AREA", "matrix": translation(0, 0, 1.98), "energy": 60.0, "size": 0.5})
    if emissive_panel:
        panel = scene.add_material({"elements": [{"type": "emission", "color": [1.0, 0.85, 0.6], "strength": 2.0}]})
        quad("panel", [(-0.8, 0.99, 0.6), (-0.4, 0.99, 0.6), (-0.4, 0.99, 1.2), (-0.8, 0.99, 1.2)], panel)
    scene.set_world({"color": [0, 0, 0]})
    camera = rotation_x(np.pi / 2)
    camera[:3, 3] = (0.0, -3.4, 1.0)
    scene.set_camera({"type": "PERSP", "matrix": camera, "lens": 35.0, "resolution_x": size, "resolution_y": size})
    return scene
