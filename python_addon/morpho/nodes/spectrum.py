"""The Spectrum node: one spectrum (illuminant, reflectance, blackbody, daylight, CSV, Gaussian,
spike, composite, from RGB, constant) with a plot of its curve. Exported by export/spectra.py.

The settings are the node's own properties, the same as MorphoSpectrum's (one definition,
properties/spectrum.py), so a file opened without the add-on keeps them as plain ID properties
of the node. `node.spectrum` returns the node itself, so that scripts write
node.spectrum.source as they write light.morpho.spectrum.source."""

import bpy

from ..properties.spectrum import SpectrumMethods, spectrum_properties
from .base import MorphoNode
from .spectrum_ui import draw_spectrum


class MorphoNodeSpectrum(MorphoNode, SpectrumMethods, bpy.types.Node):
    """A spectrum for Morpho: link it into Morpho Material's Reflectance, or into the Color of a
    BSDF, a light's Emission or the world's Background. From RGB: a texture linked into Color
    makes the reflectance that colour upsampled at each hit"""
    bl_idname = "MorphoNodeSpectrum"
    bl_label = "Spectrum"
    bl_icon = "COLOR"
    bl_width_default = 240
    __annotations__ = spectrum_properties()

    @property
    def spectrum(self):
        """The spectrum settings: the node itself (see the module's docstring)."""
        return self

    def init(self, context):
        self.add_color_input()
        self.outputs.new("MorphoSocketSpectrum", "Spectrum")

    def add_color_input(self):
        """The From RGB source's Color as an input: linked to a texture (or any colour node), the
        element's reflectance is that colour upsampled per hit; unlinked, the node's own Color
        (drawn in its body) is used. Nodes made before this input existed get it from here."""
        if "Color" in self.inputs:
            return self.inputs["Color"]
        socket = self.inputs.new("NodeSocketColor", "Color")
        socket.hide_value = True  # the value is the node's Color property, drawn with the source
        return socket

    def draw_buttons(self, context, layout):
        draw_spectrum(layout, self)

    def draw_label(self):
        return f"Spectrum ({self.bl_rna.properties['source'].enum_items[self.source].name})"


classes = (MorphoNodeSpectrum,)
