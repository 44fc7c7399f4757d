# Morpho: hybrid RGB + spectral renderer for Blender (Dong et al., CGI 2006).
cmake_minimum_required(VERSION 3.20)
project(morpho LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)  # the core is linked into a Python module
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(MORPHO_BUILD_TESTS "Build the GoogleTest unit tests" ON)
option(MORPHO_BUILD_BENCH "Build the Google Benchmark kernels" ON)

# Blender and our module use Debian's Python 3.11; pyenv's python3 on PATH has no numpy.
# Pin it before pybind11 looks for an interpreter (see shared/TOOLCHAIN.md).
set(Python_EXECUTABLE /usr/bin/python3.11 CACHE FILEPATH "Python interpreter the module is built for")
find_package(Python 3.11 EXACT REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 CONFIG REQUIRED)
find_package(embree 3 REQUIRED)
find_package(TBB REQUIRED)
find_package(PkgConfig REQUIRED)
# find_package(OpenImageIO) is broken on Debian 12; pkg-config works.
pkg_check_modules(OIIO REQUIRED IMPORTED_TARGET OpenImageIO)

# -Wno-missing-field-initializers: element and description structs are aggregates whose members
# have default member initializers; naming the first few and leaving the rest to their defaults is
# the idiom (GCC 12 warned ~190 times about it, which hid warnings that matter: one was a test that
# never made the empty file it tested).
add_compile_options(-Wall -Wextra -Wno-unused-parameter -Wno-missing-field-initializers)

# make test-sanitize: AddressSanitizer + UndefinedBehaviorSanitizer, every finding fatal (its own
# build directory, build-sanitize; the module then needs libasan preloaded into Python).
option(MORPHO_SANITIZE "Build with -fsanitize=address,undefined" OFF)
if(MORPHO_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

# The core library: C++ only, no Python, no Blender. Each area adds its sources.
add_library(morpho_core_lib STATIC)
target_include_directories(morpho_core_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/core ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(morpho_core_lib PUBLIC embree TBB::tbb ${CMAKE_DL_LIBS})
# OpenImageIO (image textures, the spectral EXR) is a plugin the core loads on first use
# (core/base/oiio_plugin.h): OIIO links ~250 libraries, 0.5 CPU s of loader time per process,
# which a farm tile or a render without textures and spectral EXR does not pay. It sits beside
# the module (build/python, the add-on) and exports its functions (the unit tests link it).
add_library(morpho_oiio SHARED)
target_link_libraries(morpho_oiio PRIVATE morpho_core_lib PkgConfig::OIIO)
target_link_options(morpho_oiio PRIVATE -Wl,--as-needed -Wl,-z,defs)
# Its functions stay exported (the unit tests call them), but none is interposed: with
# -fno-semantic-interposition GCC calls them directly and may inline them (a texture lookup's
# ImageTable::lookup -> lookup_tile -> read_resident -> read_level went through the PLT per probe).
target_compile_options(morpho_oiio PRIVATE -fno-math-errno -fno-semantic-interposition)
set_target_properties(morpho_oiio PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python)
# The core is linked into one Python module and nothing outside it calls the core, so its
# functions need no export. With default visibility and -fPIC every call between them goes
# through the PLT and GCC may not inline them even inside one file (an exported function could be
# interposed); in the path integrator's per-sample loop that was several indirect calls per
# vertex. -fno-math-errno makes sqrt one instruction without an errno branch. Neither changes a
# computed value (nothing reads errno), so images stay bit for bit the same.
set_target_properties(morpho_core_lib PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
target_compile_options(morpho_core_lib PRIVATE -fno-math-errno)

if(MORPHO_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  # One gtest binary; every area adds its *_test.cpp files beside the code they test.
  add_executable(morpho_tests)
  target_link_libraries(morpho_tests PRIVATE morpho_core_lib morpho_oiio PkgConfig::OIIO GTest::gtest_main)
  # One ctest entry for the whole binary: a process per test cost ~1 s each (OIIO, TBB start-up).
  add_test(NAME morpho_tests COMMAND morpho_tests --gtest_brief=1)
endif()

add_subdirectory(tools)
add_subdirectory(core)
add_subdirectory(bindings)
if(MORPHO_BUILD_BENCH)
  add_subdirectory(bench)
endif()
