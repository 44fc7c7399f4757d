# shading: the shader-node VM (programs compiled by the add-on from Blender node trees), its
# operations (one family per file), textures through OpenImageIO, per-hit material inputs.
# The image table and its tiled copies link OpenImageIO: they are built into the plugin
# libmorpho_oiio.so (base/oiio_plugin.h), which the core loads on a scene's first image.
target_sources(morpho_oiio PRIVATE image_table.cpp image_table_kinds.cpp image_table_tiles.cpp memory_image_input.cpp tile_cache.cpp tiled_texture.cpp)
target_sources(morpho_core_lib PRIVATE
  color_util.cpp
  held_image.cpp  # OIIO's headers only (resident_lookup.h's fmath): no OIIO library
  hit_context.cpp
  images.cpp
  material_inputs.cpp
  noise.cpp
  op_bsdf_inputs.cpp
  op_color.cpp
  op_geometry.cpp
  op_image.cpp
  op_math.cpp
  op_normal.cpp
  op_ramp.cpp
  op_table.cpp
  op_texture.cpp
  program.cpp
  voronoi.cpp
)
if(MORPHO_BUILD_TESTS)
  target_sources(morpho_tests PRIVATE
    held_image_test.cpp
    hit_context_test.cpp
    image_table_test.cpp
    material_inputs_test.cpp
    noise_test.cpp
    op_color_test.cpp
    op_math_test.cpp
    program_test.cpp
    resident_lookup_test.cpp
    svm_math_test.cpp
    tile_cache_test.cpp
    tiled_texture_test.cpp
  )
endif()
