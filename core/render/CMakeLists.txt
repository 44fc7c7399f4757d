# render: camera, lights, materials, radiance, film, integrator, tiled renderer, progressive session.
target_sources(morpho_core_lib PRIVATE
  camera.cpp
  film.cpp
  integrator.cpp
  light.cpp
  material.cpp
  ray_benchmark.cpp
  render_mode.cpp
  render_session.cpp
  renderer.cpp
  scene.cpp
  spectral_auto.cpp
  spectral_basis.cpp
  spectral_exr.cpp
  spectral_sample.cpp
  spectral_scene.cpp
)
if(MORPHO_BUILD_TESTS)
  target_sources(morpho_tests PRIVATE
    camera_test.cpp
    integrator_alloc_test.cpp
    light_test.cpp
    material_test.cpp
    render_session_test.cpp
    renderer_test.cpp
    scene_edit_test.cpp
    spectral_exr_test.cpp
    spectral_sample_test.cpp
  )
endif()
