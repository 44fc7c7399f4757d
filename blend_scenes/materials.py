"""The RGB materials of the scenes: ordinary Blender shader nodes (Diffuse, Glossy, Add
Shader), which Morpho reads as RGB elements (docs/BLENDER.md, Materials), and the textured
ones an artist would make of image textures (a Principled BSDF with Image Texture colour and
alpha and a tangent-space Normal Map). The spectral ones are in spectral_materials.py.
"""

import bpy


def new_material(name):
    """A material with an empty node tree but its Material Output: (material, nodes, output)."""
    material = bpy.data.materials.new(name)
    material.use_nodes = True
    nodes = material.node_tree
    nodes.nodes.clear()
    output = nodes.nodes.new("ShaderNodeOutputMaterial")
    output.location = (600, 0)
    return material, nodes, output


def node(nodes, kind, location, **inputs):
    """A new node of `kind`; RGB tuples given for colour inputs get alpha 1."""
    new = nodes.nodes.new(kind)
    new.location = location
    for key, value in inputs.items():
        rgba = isinstance(value, tuple) and len(value) == 3
        new.inputs[key].default_value = (*value, 1.0) if rgba else value
    return new


def add_up(nodes, shaders, socket):
    """Add Shader nodes chaining `shaders` into `socket`: the elements add (Dong et al.)."""
    total = shaders[0]
    for k, shader in enumerate(shaders[1:]):
        add = node(nodes, "ShaderNodeAddShader", (300, -150 * k))
        nodes.links.new(total.outputs[0], add.inputs[0])
        nodes.links.new(shader.outputs[0], add.inputs[1])
        total = add
    nodes.links.new(total.outputs[0], socket)


def viewport(material, rgb):
    material.diffuse_color = (*[float(min(max(c, 0.0), 1.0)) for c in rgb], 1.0)


def diffuse(name, colour):
    material, nodes, output = new_material(name)
    add_up(nodes, [node(nodes, "ShaderNodeBsdfDiffuse", (0, 0), Color=colour, Roughness=0.0)],
           output.inputs["Surface"])
    viewport(material, colour)
    return material


def glossy_over_diffuse(name, colour, gloss, roughness):
    """A diffuse base plus a neutral glossy sheen (leaves, petals, plastic)."""
    material, nodes, output = new_material(name)
    base = node(nodes, "ShaderNodeBsdfDiffuse", (0, 100), Color=colour, Roughness=0.0)
    sheen = node(nodes, "ShaderNodeBsdfGlossy", (0, -100), Color=(gloss, gloss, gloss),
                 Roughness=roughness)
    add_up(nodes, [base, sheen], output.inputs["Surface"])
    viewport(material, colour)
    return material


def leaf(name="Leaf", colour=(0.045, 0.15, 0.02)):
    return glossy_over_diffuse(name, colour, 0.035, 0.5)


def stem(name="Stem", colour=(0.09, 0.15, 0.035)):
    return glossy_over_diffuse(name, colour, 0.03, 0.5)


def vein(name="Leaf vein", colour=(0.16, 0.26, 0.05)):
    return glossy_over_diffuse(name, colour, 0.05, 0.4)


def petal(name="Petal", colour=(0.75, 0.12, 0.3)):
    return glossy_over_diffuse(name, colour, 0.03, 0.35)


def disc(name="Disc", colour=(0.8, 0.5, 0.02)):
    return glossy_over_diffuse(name, colour, 0.04, 0.5)


def beetle_body(name="Beetle underside", colour=(0.05, 0.03, 0.012)):
    """The legs' joints, underside and antennae: dark reddish-brown chitin with a sheen."""
    return glossy_over_diffuse(name, colour, 0.12, 0.25)


def beetle_eyes(name="Beetle eyes"):
    return glossy_over_diffuse(name, (0.01, 0.01, 0.01), 0.3, 0.08)


def ground(name="Ground", colour=(0.18, 0.18, 0.18)):
    return diffuse(name, colour)


def glossy(name, colour, roughness):
    """One Glossy BSDF with GGX (Cycles' tinted microfacet reflection, no Fresnel)."""
    material, nodes, output = new_material(name)
    shader = node(nodes, "ShaderNodeBsdfGlossy", (0, 0), Color=colour, Roughness=roughness)
    shader.distribution = "GGX"
    add_up(nodes, [shader], output.inputs["Surface"])
    viewport(material, colour)
    return material


def emission(name, colour, strength):
    """An Emission shader: a mesh light (radiance colour x strength, from both sides)."""
    material, nodes, output = new_material(name)
    add_up(nodes, [node(nodes, "ShaderNodeEmission", (0, 0), Color=colour, Strength=strength)],
           output.inputs["Surface"])
    viewport(material, colour)
    return material


def image_node(nodes, image, location, interpolation="Linear"):
    texture = node(nodes, "ShaderNodeTexImage", location)
    texture.image = image
    texture.interpolation = interpolation
    return texture


def textured_blade(name, albedo, normal=None, roughness=0.45, specular=0.35, viewport_rgb=None):
    """A leaf or petal from its images: a Principled BSDF whose Base Color and Alpha are the
    colour image's (the alpha cuts the blade's outline, bites and holes: Cycles' transparent
    bounces and shadows), and whose Normal is a tangent-space Normal Map of the UV map "UVMap"
    (`normal`: a Non-Color image), for the veins' relief."""
    material, nodes, output = new_material(name)
    principled = node(nodes, "ShaderNodeBsdfPrincipled", (200, 0), Roughness=roughness,
                      Specular=specular)
    colour = image_node(nodes, albedo, (-300, 150))
    nodes.links.new(colour.outputs["Color"], principled.inputs["Base Color"])
    nodes.links.new(colour.outputs["Alpha"], principled.inputs["Alpha"])
    if normal is not None:
        relief = image_node(nodes, normal, (-500, -250))
        normal_map = node(nodes, "ShaderNodeNormalMap", (-150, -250))
        normal_map.space = "TANGENT"
        normal_map.uv_map = "UVMap"
        nodes.links.new(relief.outputs["Color"], normal_map.inputs["Color"])
        nodes.links.new(normal_map.outputs["Normal"], principled.inputs["Normal"])
    nodes.links.new(principled.outputs["BSDF"], output.inputs["Surface"])
    material.blend_method = "HASHED"        # the viewport (Eevee) shows the cut-outs too
    material.shadow_method = "HASHED"
    viewport(material, viewport_rgb or (0.1, 0.3, 0.05))
    return material
