# geometry: triangle meshes and the Embree wrapper.
target_sources(morpho_core_lib PRIVATE mesh.cpp motion.cpp embree_scene.cpp)
if(MORPHO_BUILD_TESTS)
  target_sources(morpho_tests PRIVATE embree_scene_test.cpp motion_test.cpp)
endif()
