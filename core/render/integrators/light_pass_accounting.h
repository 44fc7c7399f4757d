// The light passes along one camera sample's path (Cycles 3.4's DiffDir ... Env, Color, AO; the
// contract is render/pass_contributions.h): to which kind of first scattering event a
// contribution belongs, direct (scattered once) or indirect, and through which throughput it
// reaches the passes. The path integrator (integrators/path.cpp) calls it at each event of the
// path; nothing here changes Combined.
//
// A path is split by the kind of its first event (render/bsdf/lobe_kind.h). Unrecorded paths
// carry one throughput per kind (beta, grey with the first factor's share of that kind only;
// they sum to the path's). A path recorded for the hybrid fold-back (integrators/hybrid_path.h)
// from a later vertex keeps the per-kind throughputs of its forward prefix; one recorded from
// the camera's hit keeps that first factor split by kind instead, and the light of the records
// at vertex 1 (the first surface after the camera's hit and the transparent surfaces crossed
// before it) apart, direct from indirect, so each folds back through what those crossings let
// through.
#pragma once

#include <cstdint>
#include <vector>

#include "render/bsdf/bsdf.h"
#include "render/bsdf/lobe_kind.h"
#include "render/integrators/hybrid_path.h"
#include "render/integrators/primary_lobes.h"
#include "render/pass_contributions.h"
#include "render/surface_point.h"

namespace morpho {

struct PathState;
class Scene;

class LightPassAccounting {
 public:
  // Where a contribution seen by the camera ray itself goes.
  enum class CameraSeen : uint8_t { Emission, Environment };

  // The sample's passes (null, or none asked for: every call below is a no-op or is not made).
  void begin(PassContributions* passes);
  bool active() const { return passes_ != nullptr; }
  // Whether the first event is split by lobe kind: some Direct or Indirect pass is asked for.
  bool split() const { return split_kinds_ != 0; }
  // Whether the camera hit's BSDF must be evaluated and sampled by kind (add_primary has seen
  // it): its lobes scatter into two kinds or more, one of them asked for. A hit whose lobes all
  // scatter into one kind (a diffuse wall, a glossy sphere) gives that kind the whole of f: the
  // same floats as its by-kind share, which sums the same lobe values in the same order.
  bool split_by_kind() const { return (split_kinds_ & hit_kinds_) != 0 && single_kind_ < 0; }

  // The path's forward throughput (not recording) was multiplied by (rgb, grey): a transparent
  // crossing, its complement, Russian roulette or a continuation factor after the first event.
  // Only the kinds the first event gave a share carry one (none before it).
  void scale_throughputs(Rgb rgb, float grey) {
    if (live_kinds_) scale_live(rgb, grey);
  }
  void divide_throughputs(float d) {  // Russian roulette's survival probability
    if (live_kinds_) divide_live(d);
  }
  // The first event's continuation factor (call when split() at the camera's hit): f_kind its
  // split by kind where split_by_kind(), else null (the one kind takes the whole factor:
  // factor_rgb, factor_grey, already / pdf; recorded, the record's T_0). f_kind's spectral values
  // are scaled by inv_pdf here when the path is recorded.
  void set_first_factors(PathState& path, BsdfValue* f_kind, Rgb factor_rgb, float factor_grey, bool pass_grey, float inv_pdf);
  // The path starts recording at its current vertex (path.vertex).
  void start_recording(const PathState& path);

  // Contribution C of the path's current vertex, after the clamp (clamp_scale: the factor the
  // clamp applied, which by_kind still lacks). clamp_bounce < 0: seen by the camera ray;
  // by_kind: next-event estimation at the camera's hit split by lobe kind. Returns the pass, if
  // any, that takes exactly Combined's increment of C (C through the path's own prefix, the path
  // not recording): the caller adds C to it with Combined (HybridFold::add_through_prefix's
  // two-radiance form); the other passes are filed here.
  Radiance* add(PathState& path, const PathRadiance& C, int clamp_bounce, CameraSeen seen, PathRadiance* by_kind,
                float clamp_scale);
  // The camera's hit: the lobes' colours (XColor). constant: the hit's material's lobe kinds and
  // colours where its lobes are constant (primary_lobes.h), else null.
  void add_primary(PathState& path, const SurfacePoint& sp, const Bsdf& bsdf, const PrimaryLobes* constant = nullptr);
  // The camera's hit: the AO pass (Cycles' integrate_surface_ao_pass: is a cosine-distributed
  // direction about the shading normal, above the geometric surface, unoccluded within
  // ao_distance?). bs: the BSDF sample the path continues with (null: none, sampled: whether
  // Bsdf::sample succeeded). When bs chose a diffuse-type reflection lobe, its direction is such
  // a cosine sample and the path's own ray answers the question (ambient_occlusion_along), so no
  // AO ray is traced; below the geometric surface it is occluded, as Cycles counts it. Otherwise
  // (another lobe, or a terminator-offset shadow origin the path's ray does not leave from) one
  // AO ray of its own. The same expectation either way, as the two directions are drawn from
  // the same distribution independently of what decides between them.
  void ambient_occlusion(PathState& path, const Scene& scene, float ao_distance, const SurfacePoint& sp, const BsdfSample* bs,
                         bool sampled);
  // The distance the camera hit's continuation ray travelled before its next hit (infinity on a
  // miss): the AO of a shared ray.
  void ambient_occlusion_along(float distance, float ao_distance);
  // A recorded path's end: folds its records back into L (what reaches the recording vertex, as
  // HybridFold::fold_back does, the same floats) and adds the light passes' shares of it, which
  // come out of that same fold (vertex 1's direct and indirect light split on the way). Returns
  // the pass, if any, that takes exactly the pixel's increment of L (L through path.record_beta,
  // path.record_grey), for the caller to add with it.
  Radiance* fold_recorded(PathState& path, PathRadiance& L);

 private:
  void scale_live(Rgb rgb, float grey);
  void divide_live(float d);
  void set_first_factor(PathState& path, int kind, Rgb rgb, float grey, BsdfValue& f_kind, float inv_pdf);
  // L through each live kind's prefix (beta, grey) into that kind's Direct or Indirect pass.
  void add_through_kinds(PathState& path, const PathRadiance& L, bool direct, uint8_t kinds, const Rgb (&beta)[kLobeKindCount],
                         const float (&grey)[kLobeKindCount]);

  PassContributions* passes_ = nullptr;
  bool ao_along_ = false;  // the AO pass waits for the continuation ray's distance
  uint8_t split_kinds_ = 0;  // bit k: kind k's Direct or Indirect pass is asked for
  uint8_t color_kinds_ = 0;  // bit k: kind k's Color pass is asked for
  uint8_t hit_kinds_ = 0;    // bit k: a lobe of the camera hit's BSDF scatters into kind k (lobe_kinds)
  int8_t single_kind_ = -1;  // the one kind of hit_kinds_, -1 for none or several
  // Bit k: kind k is asked for and the first event gave it a share (set_first_factors); the
  // others' throughputs stay 0 and carry nothing. record_live_kinds_: the same when recording started.
  uint8_t live_kinds_ = 0, record_live_kinds_ = 0;
  bool first_from_record_ = false;  // the one kind's T_0 is the camera hit's record's factor
  // The first event's one kind (single_kind_) on a path not recorded there: its throughput is the
  // path's own (set_first_factors); record_follows_path_: so when recording started.
  bool follows_path_ = false, record_follows_path_ = false;
  Rgb kind_beta_[kLobeKindCount];
  float kind_grey_[kLobeKindCount] = {};
  Rgb record_kind_beta_[kLobeKindCount];
  float record_kind_grey_[kLobeKindCount] = {};
  bool recorded_from_camera_ = false;
  PathFactor first_factor_[kLobeKindCount];
  // Recorded from the camera's hit: the direct and indirect light of records 1 .. vertex1_records_
  // (slot j - 1 for record j), the records of vertex 1.
  int vertex1_records_ = 0;
  std::vector<PathRadiance>* direct_ = nullptr;
  std::vector<PathRadiance>* indirect_ = nullptr;
  PathRadiance vertex1_direct_, vertex1_indirect_;  // scratch of fold_recorded
  GatheredLight gathered_;  // scratch of fold_recorded
};

}  // namespace morpho
