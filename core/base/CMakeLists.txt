# base: math, RGB, errors.
target_sources(morpho_core_lib PRIVATE error.cpp pixel_buffer.cpp)
if(MORPHO_BUILD_TESTS)
  target_sources(morpho_tests PRIVATE math_test.cpp pixel_buffer_test.cpp)
endif()
