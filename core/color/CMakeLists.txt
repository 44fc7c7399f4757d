# color: spectra, CIE colorimetry, illuminants, RGB <-> spectrum, optical constants, CSV, data.

# The CSV files of core/data, embedded into the library as string literals at build time.
set(MORPHO_DATA_DIR ${PROJECT_SOURCE_DIR}/core/data)
set(MORPHO_DATA_FILES
  cie1931_2deg_cmf.csv cie1964_10deg_cmf.csv
  cie_illuminant_d65.csv cie_illuminant_d50.csv cie_illuminant_a.csv cie_illuminants_f1_f12.csv
  cie_daylight_components_s0_s1_s2.csv cie_tcs_reflectances.csv colorchecker24_ohta1997.csv
  au_johnson_christy1972.csv ag_johnson_christy1972.csv cu_johnson_christy1972.csv al_rakic1995.csv
  water_hale_querry1973.csv sio2_malitson1965_fused_silica.csv
  mgf2_dodge1984_ordinary.csv mgf2_dodge1984_extraordinary.csv
  tio2_devore1951_rutile_ordinary.csv tio2_devore1951_rutile_extraordinary.csv tio2_siefke2016_ald_film.csv
  chitin_leertouwer2011_cauchy.csv smooth_rgb_basis.csv)
set(MORPHO_GENERATED_DIR ${PROJECT_BINARY_DIR}/generated/color)
list(TRANSFORM MORPHO_DATA_FILES PREPEND ${MORPHO_DATA_DIR}/ OUTPUT_VARIABLE morpho_data_paths)
add_custom_command(
  OUTPUT ${MORPHO_GENERATED_DIR}/embedded_data_files.cpp
  COMMAND ${CMAKE_COMMAND} -E make_directory ${MORPHO_GENERATED_DIR}
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${MORPHO_GENERATED_DIR}/embedded_data_files.cpp -DDATA_DIR=${MORPHO_DATA_DIR}
          "-DFILES=${MORPHO_DATA_FILES}" -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_data.cmake
  DEPENDS ${morpho_data_paths} ${CMAKE_CURRENT_SOURCE_DIR}/embed_data.cmake
  COMMENT "Embedding core/data CSV files"
  VERBATIM)

# The part of color/ that the build-time table optimiser (tools/) needs too: compiled once, linked
# into the tool and into morpho_core_lib.
add_library(morpho_color_base OBJECT
  csv.cpp
  embedded_data.cpp
  ${MORPHO_GENERATED_DIR}/embedded_data_files.cpp
  spectrum_tabulated.cpp
  spectrum_dense.cpp
  colorimetry.cpp
  illuminant.cpp
  sigmoid_fit.cpp)
target_include_directories(morpho_color_base PUBLIC ${PROJECT_SOURCE_DIR}/core)
target_sources(morpho_core_lib PRIVATE $<TARGET_OBJECTS:morpho_color_base>)

# The Jakob-Hanika coefficient table, optimised at build time by tools/jakob_hanika_table.cpp and
# embedded with .incbin (it is ~9 MB at 64^3; as source text it would compile slowly).
set(MORPHO_JH_TABLE_RESOLUTION 64 CACHE STRING "Per-axis resolution of the Jakob-Hanika RGB coefficient table")
set(MORPHO_JH_TABLE_FILE ${MORPHO_GENERATED_DIR}/jakob_hanika_srgb_${MORPHO_JH_TABLE_RESOLUTION}.bin)
add_custom_command(
  OUTPUT ${MORPHO_JH_TABLE_FILE}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${MORPHO_GENERATED_DIR}
  COMMAND $<TARGET_FILE:morpho_jh_table_gen> --resolution ${MORPHO_JH_TABLE_RESOLUTION} --output ${MORPHO_JH_TABLE_FILE}
  # The generator expression orders the build after the tool without re-running the ~15 s
  # optimisation each time the tool relinks; these are the inputs the table depends on.
  DEPENDS ${PROJECT_SOURCE_DIR}/tools/jakob_hanika_table.cpp sigmoid_fit.cpp sigmoid_fit.h sigmoid_polynomial.h
          colorimetry.cpp colorimetry.h illuminant.cpp
          ${MORPHO_DATA_DIR}/cie1931_2deg_cmf.csv ${MORPHO_DATA_DIR}/cie_illuminant_d65.csv
  COMMENT "Optimising the Jakob-Hanika sRGB coefficient table (${MORPHO_JH_TABLE_RESOLUTION}^3 x 3)"
  VERBATIM)
configure_file(jakob_hanika_table_blob.cpp.in ${MORPHO_GENERATED_DIR}/jakob_hanika_table_blob.cpp @ONLY)
set_source_files_properties(${MORPHO_GENERATED_DIR}/jakob_hanika_table_blob.cpp PROPERTIES
  OBJECT_DEPENDS ${MORPHO_JH_TABLE_FILE})
# Listing the .bin as a (non-compiled) source attaches the custom command to this target.
add_library(morpho_color_tables OBJECT ${MORPHO_GENERATED_DIR}/jakob_hanika_table_blob.cpp ${MORPHO_JH_TABLE_FILE})
add_dependencies(morpho_color_tables morpho_jh_table_gen)
target_sources(morpho_core_lib PRIVATE $<TARGET_OBJECTS:morpho_color_tables>)

target_sources(morpho_core_lib PRIVATE
  spectrum_sampled.cpp
  cosine_series.cpp
  spike_detection.cpp
  spectrum_composite.cpp
  composite_basis.cpp
  upsampling.cpp
  upsampling_jakob_hanika.cpp
  upsampling_sun.cpp
  blackbody.cpp
  daylight.cpp
  optical_constants.cpp
  reference_reflectances.cpp
  smooth_rgb_basis.cpp)

if(MORPHO_BUILD_TESTS)
  target_sources(morpho_tests PRIVATE
    csv_test.cpp
    spectrum_tabulated_test.cpp
    spectrum_dense_test.cpp
    spectrum_sampled_test.cpp
    kernels_test.cpp
    sigmoid_polynomial_test.cpp
    cosine_series_test.cpp
    spike_detection_test.cpp
    spectrum_composite_test.cpp
    composite_basis_test.cpp
    upsampling_jakob_hanika_test.cpp
    jakob_hanika_cache_test.cpp
    upsampling_sun_test.cpp
    colorimetry_test.cpp
    illuminant_test.cpp
    blackbody_test.cpp
    daylight_test.cpp
    optical_constants_test.cpp
    reference_reflectances_test.cpp
    smooth_rgb_basis_test.cpp)
endif()

# CIEDE2000, for choosing the spectral resolution a scene needs (render/spectral_auto.h).
target_sources(morpho_core_lib PRIVATE color_difference.cpp)
if(MORPHO_BUILD_TESTS)
  target_sources(morpho_tests PRIVATE color_difference_test.cpp)
endif()
