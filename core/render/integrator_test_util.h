// What an integrator test shades with: a scene's spectral tables, its integrator, one thread's
// spectral sample and ray counters, built in the order the renderer builds them
// (renderer.cpp: SpectralScene before the Integrator that reads it). The scene must be prepared
// (Scene::prepare, Scene::prepare_shading) before; the harness refers to it and must not outlive it.
#pragma once

#include "render/camera.h"
#include "render/integrator.h"
#include "render/spectral_sample.h"
#include "render/spectral_scene.h"

namespace morpho::test {

struct ShadingHarness {
  ShadingHarness(const Scene& scene, const RenderSettings& settings)
      : spectral_scene(scene, settings), integrator(scene, settings, &spectral_scene), spectral(&spectral_scene) {}
  ShadingHarness(const ShadingHarness&) = delete;  // integrator and spectral point at spectral_scene
  ShadingHarness& operator=(const ShadingHarness&) = delete;

  SpectralScene spectral_scene;
  Integrator integrator;
  SpectralSample spectral;
  RayCounters counters;
};

// A square-pixel camera on the +Z axis at `distance`, looking down -Z at the origin.
inline CameraDesc camera_on_z_axis(float distance, int resolution) {
  CameraDesc camera;
  camera.world_from_camera.m[2][3] = distance;
  camera.resolution_x = camera.resolution_y = resolution;
  return camera;
}

}  // namespace morpho::test
