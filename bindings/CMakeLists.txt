# The pybind11 module morpho_core: a thin face over core/, one file per concept area.
pybind11_add_module(morpho_core
  module.cpp
  bind_color.cpp
  bind_optics.cpp
  bind_render.cpp
  bind_session.cpp
  dict_reader.cpp
  numpy_arrays.cpp
  py_scene.cpp
  program_desc.cpp
  render_desc.cpp
  scene_desc.cpp
  spectrum_desc.cpp
)
target_link_libraries(morpho_core PRIVATE morpho_core_lib)
set_target_properties(morpho_core PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python)
# The OpenImageIO plugin the module loads on first use (core/base/oiio_plugin.h), beside it.
add_dependencies(morpho_core morpho_oiio)

# The installable add-on: build/addon/addons/morpho (usable as BLENDER_USER_SCRIPTS=build/addon)
# and build/morpho_addon.zip (Preferences > Add-ons > Install...). Both carry the compiled module.
add_custom_target(addon ALL
  COMMAND ${Python_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/build_addon.py
          --source ${PROJECT_SOURCE_DIR}/python_addon/morpho
          --module $<TARGET_FILE:morpho_core>
          --plugin $<TARGET_FILE:morpho_oiio>
          --out-dir ${CMAKE_BINARY_DIR}/addon/addons
          --zip ${CMAKE_BINARY_DIR}/morpho_addon.zip
  DEPENDS morpho_core morpho_oiio
  COMMENT "Packaging the Blender add-on"
  VERBATIM)
