"""view_layer.morpho: Morpho's render passes of a view layer. Declarative."""

import bpy


class MorphoViewLayerSettings(bpy.types.PropertyGroup):
    use_pass_hybrid: bpy.props.BoolProperty(
        name="Hybrid Passes",
        description="Write the RGB part, the spectral part (as RGB) and the spectral mask of the "
                    "hybrid colour as render passes (Combined = RGB part + spectral part). Off by "
                    "default, like Cycles' extra passes: keeping the two parts apart costs memory",
        default=False,
    )


classes = (MorphoViewLayerSettings,)
