"""scene.morpho: Morpho's render settings. Unset defaults are not saved in .blend files, so
changing a default here changes old files: keep them stable."""

import bpy

from ..export import settings
from .enum_items import numbered


class MorphoRenderSettings(bpy.types.PropertyGroup):
    samples: bpy.props.IntProperty(
        name="Samples",
        description="Camera rays per pixel, stratified over the pixel",
        default=16, min=1, max=1 << 16, soft_max=4096,
    )
    preview_samples: bpy.props.IntProperty(
        name="Viewport Samples",
        description="Camera rays per pixel the Rendered viewport accumulates before it stops",
        default=32, min=1, max=1 << 16, soft_max=4096,
    )
    preview_pixel_size: bpy.props.EnumProperty(
        name="Pixel Size", description="Pixel size of the Rendered viewport, in screen pixels",
        items=numbered(settings.PIXEL_SIZES), default="AUTO",
    )
    preview_start_resolution: bpy.props.IntProperty(
        name="Start Pixels",
        description="The viewport's first picture has about this many pixels along each side; each next "
                    "one doubles them up to the full resolution (as Cycles' Start Pixels)",
        default=64, min=0, soft_min=8, max=16384, subtype="PIXEL",
    )
    max_depth: bpy.props.IntProperty(
        name="Max Depth",
        description="Whitted integrator: maximum number of specular bounces (mirror, glass) a camera ray follows",
        default=8, min=0, max=1024, soft_max=64,
    )
    # Cycles' Light Paths, with its names, meanings and defaults (the path integrator).
    integrator: bpy.props.EnumProperty(
        name="Integrator", description="How light is transported", items=numbered(settings.INTEGRATORS),
        default="PATH",
    )
    max_bounces: bpy.props.IntProperty(
        name="Total", description="Total maximum number of bounces",
        default=settings.LIGHT_PATH_DEFAULTS["max_bounces"], min=0, max=1024,
    )
    diffuse_bounces: bpy.props.IntProperty(
        name="Diffuse", description="Maximum number of diffuse reflection bounces, bounded by total maximum",
        default=settings.LIGHT_PATH_DEFAULTS["diffuse_bounces"], min=0, max=1024,
    )
    glossy_bounces: bpy.props.IntProperty(
        name="Glossy", description="Maximum number of glossy reflection bounces, bounded by total maximum",
        default=settings.LIGHT_PATH_DEFAULTS["glossy_bounces"], min=0, max=1024,
    )
    transmission_bounces: bpy.props.IntProperty(
        name="Transmission", description="Maximum number of transmission bounces, bounded by total maximum",
        default=settings.LIGHT_PATH_DEFAULTS["transmission_bounces"], min=0, max=1024,
    )
    transparent_max_bounces: bpy.props.IntProperty(
        name="Transparent", description="Maximum number of transparent bounces",
        default=settings.LIGHT_PATH_DEFAULTS["transparent_max_bounces"], min=0, max=1024,
    )
    sample_clamp_direct: bpy.props.FloatProperty(
        name="Direct Light", description="If non-zero, the maximum value for a direct sample, higher values "
        "will be scaled down to avoid too much noise and slow convergence at the cost of accuracy",
        default=settings.LIGHT_PATH_DEFAULTS["sample_clamp_direct"], min=0.0, max=1e8,
    )
    sample_clamp_indirect: bpy.props.FloatProperty(
        name="Indirect Light", description="If non-zero, the maximum value for an indirect sample, higher "
        "values will be scaled down to avoid too much noise and slow convergence at the cost of accuracy",
        default=settings.LIGHT_PATH_DEFAULTS["sample_clamp_indirect"], min=0.0, max=1e8,
    )
    threads: bpy.props.IntProperty(
        name="Threads",
        description="Render threads; 0 follows Blender's Output > Performance setting "
                    "(all cores unless fixed, or blender -t N)",
        default=0, min=0, max=1024,
    )
    seed: bpy.props.IntProperty(
        name="Seed",
        description="Seed of the sample pattern",
        default=0, min=0,
    )
    texture_memory_mb: bpy.props.FloatProperty(
        name="Texture Cache",
        description="Memory for image textures (OpenImageIO's texture cache, MB): tiles beyond it are "
                    "read again from their files when needed",
        default=1024.0, min=16.0, soft_max=16384.0,
    )
    use_animated_seed: bpy.props.BoolProperty(
        name="Animated Seed",
        description="A different sample pattern on every frame, so that the noise does not stay "
                    "fixed on the screen while the picture moves (off, as Cycles' default: every "
                    "frame draws the same pattern)",
        default=False,
    )
    mode: bpy.props.EnumProperty(
        name="Mode", description="Where Morpho does spectral work", items=numbered(settings.MODES),
        default="hybrid",
    )
    representation: bpy.props.EnumProperty(
        name="Representation", description="How the spectral part of a colour is represented",
        items=numbered(settings.REPRESENTATIONS), default="sampled",
    )
    spectral_samples: bpy.props.IntProperty(
        name="Wavelengths",
        description="Sampled: bins over the range; Hero: wavelengths per camera sample (at most 64)",
        default=16, min=1, max=416, soft_max=128,
    )
    fourier_terms: bpy.props.IntProperty(
        name="Fourier Terms", description="Composite: background coefficients M",
        default=8, min=1, max=64,
    )
    max_spikes: bpy.props.IntProperty(
        name="Max Spikes", description="Composite: emission lines K kept from the lights at most",
        default=16, min=0, max=256,
    )
    lambda_min_nm: bpy.props.IntProperty(
        name="Min Wavelength", description="Start of the rendered spectrum (nm)",
        default=380, min=360, max=829, subtype="NONE",
    )
    lambda_max_nm: bpy.props.IntProperty(
        name="Max Wavelength", description="End of the rendered spectrum (nm)",
        default=780, min=361, max=830,
    )
    upsampling: bpy.props.EnumProperty(
        name="Upsampling", description="How RGB colours become spectra where spectral work needs them",
        items=numbered(settings.UPSAMPLING), default="jakob_hanika",
    )
    filter_width: bpy.props.FloatProperty(
        name="Pixel Filter Width",
        description="Width in pixels of the box over which camera samples are spread (Cycles' Pixel "
                    "Filter with a Box); 0 samples every pixel at its centre",
        default=1.0, min=0.0, max=10.0, soft_max=3.0, subtype="PIXEL",
    )
    spectral_exr_content: bpy.props.EnumProperty(
        name="Spectral EXR Content", description="What the spectral EXR's wavelength channels hold",
        items=numbered(settings.SPECTRAL_EXR_CONTENTS), default="complete",
    )
    spectral_exr: bpy.props.StringProperty(
        name="Spectral EXR",
        description="Also write the per-pixel spectrum as a spectral EXR (Fichet et al. 2021) to this "
                    "path; '//' is the .blend file's folder, # the frame number; empty: off",
        subtype="FILE_PATH", default="",
    )


def register():
    bpy.utils.register_class(MorphoRenderSettings)
    bpy.types.Scene.morpho = bpy.props.PointerProperty(type=MorphoRenderSettings)


def unregister():
    del bpy.types.Scene.morpho
    bpy.utils.unregister_class(MorphoRenderSettings)
