# Each concept area lists its own sources and the tests beside them.
add_subdirectory(base)
add_subdirectory(color)
add_subdirectory(optics)
add_subdirectory(geometry)
add_subdirectory(render)
add_subdirectory(shading)
