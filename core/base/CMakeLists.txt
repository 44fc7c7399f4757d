# base: math, RGB, errors.
target_sources(morpho_core_lib PRIVATE error.cpp oiio_plugin.cpp pixel_buffer.cpp)
target_sources(morpho_oiio PRIVATE oiio_plugin_api.cpp)
if(MORPHO_BUILD_TESTS)
  target_sources(morpho_tests PRIVATE math_test.cpp pixel_buffer_test.cpp)
endif()
