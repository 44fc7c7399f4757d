// The state of one camera sample's path in the path integrator (integrators/path.cpp): its
// throughputs, the hybrid fold-back's records (integrators/hybrid_path.h), the previous
// vertex's MIS data, the bounce counts and the light-pass accounting.
#pragma once

#include <vector>

#include "render/bsdf/shading_context.h"
#include "render/integrators/bounce_limits.h"
#include "render/integrators/hybrid_path.h"
#include "render/integrators/integrator_types.h"
#include "render/integrators/light_pass_accounting.h"
#include "render/radiance.h"
#include "render/sample_stream.h"
#include "render/spectral_sample.h"
#include "render/spectral_scene.h"

namespace morpho {

struct PathState {
  const SampleStream& samples;
  SpectralSample& spectral;
  RayCounters& counters;
  ShadingContext ctx;
  HybridFold fold;
  // The thread's record storage (reused, no allocation per sample), looked up on the first
  // record: most paths never record, and a thread_local in a shared library costs a
  // __tls_get_addr call per lookup.
  std::vector<PathVertexRecord>& (*records_of_thread)();
  std::vector<PathVertexRecord>* records = nullptr;
  bool spectral_active;
  // The camera ray's time within the shutter (motion blur): every bounce, shadow ray and light
  // sample of the path sees the scene at this time, so moving objects blur in reflections,
  // indirect light and shadows as they do to the camera (Cycles' state->ray.time).
  float time;

  Radiance pixel;
  int vertex = 0;           // scattering events before the current vertex (Cycles' bounce)
  Rgb beta{1.0f, 1.0f, 1.0f};
  float grey = 1.0f;        // the all-grey part of beta (passes the spectral part to the camera)
  Rgb proxy{1.0f, 1.0f, 1.0f};  // RGB estimate of the throughput, for Russian roulette and clamps
  float rr_scale = 1.0f;    // 1 / survival probability at the current vertex while recording
  bool recording = false;   // from the first spectral vertex on, vertices are recorded
  int n_records = 0;
  Rgb record_beta;          // the forward prefix when recording started
  float record_grey = 1.0f;
  bool prev_delta = true;   // camera ray or delta lobe: the next light hit is not MIS-weighted
  float pass_distance = 0.0f;  // how far the ray has come through transparent surfaces since prev_p
  bool specular_chain = true;  // only delta lobes since the camera
  float prev_pdf = 0.0f;
  Vec3 prev_p;
  PathBounces bounces;
  LightPassAccounting light_passes;

  PathState(const SampleStream& s, SpectralSample& sp, RayCounters& c, const SpectralScene* scene, RgbToSpectrumMethod method,
            float shutter_time, std::vector<PathVertexRecord>& (*thread_records)())
      : samples(s), spectral(sp), counters(c), ctx(sp, scene), fold(sp, method), records_of_thread(thread_records),
        spectral_active(sp.active()), time(shutter_time) {}

  // Whether a light source must give its spectral form too: while recording (a spectral factor
  // may take it), or for a spectral source that may show in its own form at the camera.
  bool need_spectral_form(bool spectral_source) const {
    return spectral_active && (recording || (spectral_source && grey != 0.0f));
  }
  void push_record() {
    if (!records) records = &records_of_thread();
    if (n_records == int(records->size())) records->emplace_back();
    PathVertexRecord& r = (*records)[size_t(n_records++)];
    r.contribution.clear();
    r.factor.rgb = Rgb();
    r.factor.grey = 0.0f;
    r.factor.spectral = SampledSpectrum();
  }
  PathVertexRecord& record() { return (*records)[size_t(n_records - 1)]; }
};

}  // namespace morpho
