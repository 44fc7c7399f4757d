# render: camera, lights, materials, radiance, film, integrator, tiled renderer, progressive session.
# The spectral EXR writer links OpenImageIO: built into the plugin libmorpho_oiio.so (base/oiio_plugin.h).
target_sources(morpho_oiio PRIVATE spectral_exr.cpp)
target_sources(morpho_core_lib PRIVATE
  bsdf/anisotropic_glossy.cpp
  bsdf/bsdf.cpp
  bsdf/bsdf_at.cpp
  bsdf/clearcoat.cpp
  bsdf/dielectric.cpp
  bsdf/dispersive_dielectric.cpp
  bsdf/glossy.cpp
  bsdf/lambert.cpp
  bsdf/lobe_kind.cpp
  bsdf/mirror.cpp
  bsdf/principled_diffuse.cpp
  bsdf/principled_glass.cpp
  bsdf/sheen.cpp
  bsdf/shading_context.cpp
  bsdf/thin_film.cpp
  bsdf/translucent.cpp
  camera.cpp
  camera_packet.cpp
  cryptomatte.cpp
  data_passes.cpp
  film.cpp
  film_white_response.cpp
  integrator.cpp
  integrators/hybrid_path.cpp
  integrators/light_pass_accounting.cpp
  integrators/path.cpp
  integrators/primary_lobes.cpp
  integrators/transparency.cpp
  integrators/whitted.cpp
  light.cpp
  lights/alias_table.cpp
  lights/lamp.cpp
  lights/scene_lights.cpp
  lights/world_map.cpp
  material.cpp
  panorama.cpp
  pass_film.cpp
  passes.cpp
  ray_benchmark.cpp
  render_mode.cpp
  render_session.cpp
  render_outputs.cpp
  renderer.cpp
  scene.cpp
  scene_edit.cpp
  shutter.cpp
  spectral_auto.cpp
  spectral_basis.cpp
  spectral_image.cpp
  spectral_sample.cpp
  spectral_scene.cpp
  surface_point.cpp
)
# The SSE hit set-up of a static instance is bit for bit the scalar surface_point_from_triangle
# only while neither side's multiply-adds are contracted into FMA (GCC contracts by default, the
# intrinsics' vector operators included, once -march allows FMA): off for this file, whatever the
# target (with -march=native -O2 and contraction on: 71 FMAs, SurfacePointFromHit.* fails).
# The same for the packet camera rays (camera_packet.cpp) and the scalar generate_ray they match.
set_source_files_properties(surface_point.cpp camera.cpp camera_packet.cpp TARGET_DIRECTORY morpho_core_lib PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
if(MORPHO_BUILD_TESTS)
  target_sources(morpho_tests PRIVATE
    bsdf/bsdf_test.cpp
    bsdf/lobe_kind_test.cpp
    bsdf/lobes_test.cpp
    bsdf/lobes_limits_test.cpp
    bsdf/principled_lobes_test.cpp
    bsdf/principled_specular_test.cpp
    camera_packet_test.cpp
    camera_test.cpp
    cryptomatte_test.cpp
    film_rgb_samples_test.cpp
    film_white_response_test.cpp
    integrator_alloc_test.cpp
    integrators/path_camera_miss_test.cpp
    integrators/primary_lobes_test.cpp
    light_test.cpp
    lights/lamp_test.cpp
    lights/scene_lights_test.cpp
    lights/world_map_test.cpp
    material_test.cpp
    motion_blur_test.cpp
    panorama_test.cpp
    pass_film_test.cpp
    render_session_test.cpp
    renderer_test.cpp
    scene_edit_test.cpp
    sample_stream_test.cpp
    scene_test.cpp
    shutter_test.cpp
    spectral_exr_test.cpp
    spectral_image_test.cpp
    spectral_sample_test.cpp
    surface_point_test.cpp
  )
endif()
