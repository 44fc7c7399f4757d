# optics: sources and tests of this area.
set(MORPHO_OPTICS_SOURCES
  refractive_index.cpp
  thin_film.cpp
  thin_film_cosine_table.cpp
  thin_film_dense.cpp
  thin_film_prepared.cpp
  thin_film_presets.cpp
)
target_sources(morpho_core_lib PRIVATE ${MORPHO_OPTICS_SOURCES})
# The thin-film kernel's lane loops vectorise only if GCC may if-convert float compares and
# call sqrt without errno: neither changes a result (we never read errno or FP exception flags).
set(MORPHO_OPTICS_KERNEL_FLAGS -fno-math-errno -fno-trapping-math)
set_source_files_properties(thin_film.cpp thin_film_dense.cpp thin_film_prepared.cpp TARGET_DIRECTORY morpho_core_lib
                            PROPERTIES COMPILE_OPTIONS "${MORPHO_OPTICS_KERNEL_FLAGS}")
if(MORPHO_BUILD_TESTS)
  target_sources(morpho_tests PRIVATE
    fresnel_test.cpp
    lane_math_test.cpp
    refractive_index_test.cpp
    thin_film_test.cpp
    thin_film_cosine_table_test.cpp
    thin_film_dense_test.cpp
    thin_film_limits_test.cpp
    thin_film_prepared_test.cpp
    thin_film_presets_test.cpp
  )
endif()
