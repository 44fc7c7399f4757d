#include "render/integrators/light_pass_accounting.h"

#include <variant>

#include "render/integrators/path_state.h"
#include "render/sampling.h"
#include "render/scene.h"

namespace morpho {
namespace {

// The light pass of a first event's kind (Cycles' pass_{diffuse,glossy,transmission}_{direct,indirect}).
PassKind light_pass(int kind, bool direct) {
  constexpr PassKind kDirect[kLobeKindCount] = {PassKind::DiffuseDirect, PassKind::GlossyDirect, PassKind::TransmissionDirect};
  constexpr PassKind kIndirect[kLobeKindCount] = {PassKind::DiffuseIndirect, PassKind::GlossyIndirect,
                                                  PassKind::TransmissionIndirect};
  return direct ? kDirect[kind] : kIndirect[kind];
}
constexpr PassKind kColorPass[kLobeKindCount] = {PassKind::DiffuseColor, PassKind::GlossyColor, PassKind::TransmissionColor};

// A throughput or factor that carries nothing: its light would add zeros, so it is skipped (the
// pass then gets nothing from this sample rather than a zero).
bool carries_nothing(Rgb beta, float grey) { return beta.is_black() && grey == 0.0f; }
bool carries_nothing(const PathFactor& T) { return T.rgb.is_black() && T.grey == 0.0f && T.spectral.size() == 0; }

// Per thread: the light of vertex 1's records, kept for paths recorded from the camera's hit.
std::vector<PathRadiance>& thread_direct_records() {
  thread_local std::vector<PathRadiance> records;
  return records;
}
std::vector<PathRadiance>& thread_indirect_records() {
  thread_local std::vector<PathRadiance> records;
  return records;
}

}  // namespace

void LightPassAccounting::begin(PassContributions* passes) {
  passes_ = passes && passes->any() ? passes : nullptr;
  ao_along_ = false;
  split_kinds_ = passes_ ? passes_->split_kinds() : 0;
  color_kinds_ = passes_ ? passes_->color_kinds() : 0;
}

void LightPassAccounting::scale_live(Rgb rgb, float grey) {
  for (uint32_t kinds = live_kinds_; kinds; kinds &= kinds - 1) {
    const int i = __builtin_ctz(kinds);
    kind_beta_[i] = kind_beta_[i] * rgb;
    kind_grey_[i] *= grey;
  }
}

void LightPassAccounting::divide_live(float d) {
  for (uint32_t kinds = live_kinds_; kinds; kinds &= kinds - 1) {
    const int i = __builtin_ctz(kinds);
    kind_beta_[i] = kind_beta_[i] / d;
    kind_grey_[i] /= d;
  }
}

void LightPassAccounting::set_first_factors(PathState& path, BsdfValue* f_kind, Rgb factor_rgb, float factor_grey, bool pass_grey,
                                            float inv_pdf) {
  if (!f_kind) {
    // One kind (or none asked for): its share is the whole factor, f_kind[k] = f bit for bit.
    if (single_kind_ < 0 || !(split_kinds_ & (1u << single_kind_))) return;
    if (path.recording) {
      live_kinds_ = uint8_t(1u << single_kind_);
      first_from_record_ = true;
    } else {
      // Its throughput would be path.beta * (factor_rgb + Rgb(factor_grey)) and path.grey *
      // factor_grey, then scaled by every factor the path's own is scaled by (the same
      // operations, scale_throughputs / divide_throughputs): the path's (beta, grey) bit for bit.
      // So none is kept; its light is filed through the path's own (add, fold_recorded).
      follows_path_ = true;
    }
    return;
  }
  // A kind the hit has no lobe of has f_kind 0 (no spectral values, RGB and grey 0): its
  // throughput would be 0, which it already is, and it carries nothing.
  for (uint32_t kinds = split_kinds_ & hit_kinds_; kinds; kinds &= kinds - 1) {
    const int i = __builtin_ctz(kinds);
    BsdfValue& fk = f_kind[i];
    if (!fk.has_spectral && fk.rgb.is_black() && fk.grey == 0.0f) continue;
    const Rgb rgb = (pass_grey ? fk.rgb : fk.rgb + Rgb(fk.grey)) * inv_pdf;
    const float grey = pass_grey ? fk.grey * inv_pdf : 0.0f;
    set_first_factor(path, i, rgb, grey, fk, inv_pdf);
    live_kinds_ |= uint8_t(1u << i);
  }
}

void LightPassAccounting::set_first_factor(PathState& path, int kind, Rgb rgb, float grey, BsdfValue& f_kind, float inv_pdf) {
  if (path.recording) {  // recorded from the camera's hit: T_0 split by kind
    PathFactor& T = first_factor_[kind];
    T.rgb = rgb;
    T.grey = grey;
    T.spectral = SampledSpectrum();
    if (f_kind.has_spectral) {
      f_kind.scale(inv_pdf);
      path.spectral.coefficients_from_values(f_kind.spectral, T.spectral);
    }
  } else {  // the camera's prefix: 1, or what transparent surfaces in front let through
    kind_beta_[kind] = path.beta * (rgb + Rgb(grey));
    kind_grey_[kind] = path.grey * grey;
  }
}

void LightPassAccounting::start_recording(const PathState& path) {
  recorded_from_camera_ = path.vertex == 0;
  vertex1_records_ = 0;
  // Looked up here, not per sample: a thread_local in a shared library costs a __tls_get_addr
  // call, and only paths recorded from the camera's hit keep vertex 1's light apart.
  if (recorded_from_camera_ && split_kinds_ && !direct_) {
    direct_ = &thread_direct_records();
    indirect_ = &thread_indirect_records();
  }
  record_live_kinds_ = live_kinds_;
  record_follows_path_ = follows_path_;  // its prefix: path.record_beta, path.record_grey
  for (uint32_t kinds = live_kinds_; kinds; kinds &= kinds - 1) {
    const int i = __builtin_ctz(kinds);
    record_kind_beta_[i] = kind_beta_[i];
    record_kind_grey_[i] = kind_grey_[i];
  }
}

Radiance* LightPassAccounting::add(PathState& path, const PathRadiance& C, int clamp_bounce, CameraSeen seen, PathRadiance* by_kind,
                                   float clamp_scale) {
  PassContributions& passes = *passes_;
  // Before the first scattering event the prefix is what transparent surfaces in front of the
  // camera let through (beta, grey; 1 without them).
  // A pass that takes C through the path's own prefix takes exactly Combined's increment of it
  // where Combined takes C through that prefix too (not recording): handed back to be added with it.
  const auto through_path = [&](Radiance* r) -> Radiance* {
    if (!r || !path.recording) return r;
    path.fold.add_through_prefix(C, path.beta, path.grey, *r);
    return nullptr;
  };
  if (clamp_bounce < 0) {  // seen by the camera ray itself: nothing scattered it
    return through_path(passes.slot(seen == CameraSeen::Environment ? PassKind::Environment : PassKind::Emission));
  }
  if (!split_kinds_) return nullptr;
  const bool direct = clamp_bounce == 0;  // scattered once
  if (path.vertex == 0) {
    // Next-event estimation at the camera's hit, split by lobe kind; its prefix is the camera's
    // (no roulette before bounce 2), recorded or not. A hit of one kind gives it all of C.
    if (!by_kind) return single_kind_ >= 0 ? through_path(passes.slot(light_pass(single_kind_, true))) : nullptr;
    for (uint32_t kinds = split_kinds_ & hit_kinds_; kinds; kinds &= kinds - 1) {
      const int k = __builtin_ctz(kinds);
      Radiance* r = passes.slot(light_pass(k, true));
      if (!r || by_kind[k].is_black()) continue;
      if (clamp_scale != 1.0f) by_kind[k].scale(clamp_scale);
      path.fold.add_through_prefix(by_kind[k], path.beta, path.grey, *r);
    }
    return nullptr;
  }
  if (!path.recording) {
    if (follows_path_) return passes.slot(light_pass(single_kind_, direct));
    add_through_kinds(path, C, direct, live_kinds_, kind_beta_, kind_grey_);
    return nullptr;
  }
  // Recorded light reaches the passes when the path is folded back (add_recorded); only a path
  // recorded from the camera's hit keeps the light of vertex 1's records apart, direct or not.
  if (!recorded_from_camera_ || path.vertex != 1) return nullptr;
  const int j = path.n_records - 1;  // >= 1: record 0 is the camera's hit
  while (vertex1_records_ < j) {
    if (int(direct_->size()) == vertex1_records_) {
      direct_->emplace_back();
      indirect_->emplace_back();
    }
    (*direct_)[size_t(vertex1_records_)].clear();
    (*indirect_)[size_t(vertex1_records_)].clear();
    ++vertex1_records_;
  }
  (direct ? *direct_ : *indirect_)[size_t(j - 1)].add(C);
  return nullptr;
}

void LightPassAccounting::add_primary(PathState& path, const SurfacePoint& sp, const Bsdf& bsdf, const PrimaryLobes* constant) {
  // The kinds the first event can have: which of next-event's and the continuation's by-kind
  // splits are needed at all, and which colours can be other than 0 (add_lobe_colors adds a
  // lobe's colour only to its kinds). A constant material's were made once (primary_lobes.h).
  const PrimaryLobes kinds = constant ? *constant : primary_kinds(bsdf);
  hit_kinds_ = kinds.kinds;
  single_kind_ = kinds.single_kind;
  const uint32_t color_kinds = color_kinds_ & hit_kinds_;
  if (!color_kinds) return;
  Rgb made[kLobeKindCount];
  if (!kinds.fixed_colors) primary_colors(bsdf, sp.wo, path.ctx, path.spectral, color_kinds, made);
  const Rgb (&colors)[kLobeKindCount] = kinds.fixed_colors ? constant->colors : made;
  for (uint32_t k = color_kinds; k; k &= k - 1) {
    // A kind the hit has no lobe of (or a black one) writes nothing: its 0 would add nothing
    // to the pixel's sums (they start at +0), and the film skips a pass not written unread.
    const int i = __builtin_ctz(k);
    if (!colors[i].is_black()) passes_->add_rgb(kColorPass[i], colors[i]);
  }
}

void LightPassAccounting::ambient_occlusion(PathState& path, const Scene& scene, float ao_distance, const SurfacePoint& sp,
                                            const BsdfSample* bs, bool sampled) {
  if (!passes_->wants(PassKind::AmbientOcclusion)) return;
  // The path's ray leaves from sp.offset_origin, the AO ray from sp.shadow_origin: the same
  // point unless the terminator offset moved the shadow origin.
  const bool same_origin = sp.p_shadow.x == sp.p.x && sp.p_shadow.y == sp.p.y && sp.p_shadow.z == sp.p.z;
  if (bs && bs->cosine_reflection && same_origin) {
    ao_along_ = sampled;  // not sampled: below the geometric surface, occluded
    return;
  }
  const Vec3 d = Frame::from_normal(sp.ns).to_world(sample_cosine_hemisphere(path.samples.get(kAmbientOcclusionDimension)));
  if (dot(d, sp.ng) > 0.0f) {
    ++path.counters.shadow;
    const Ray ray{sp.shadow_origin(d), d, 0.0f, ao_distance, path.time};
    if (!scene.embree().occluded(ray)) passes_->add_rgb(PassKind::AmbientOcclusion, Rgb(1.0f));
  }
}

void LightPassAccounting::ambient_occlusion_along(float distance, float ao_distance) {
  if (!ao_along_) return;
  ao_along_ = false;
  // occluded() within t_max = ao_distance: unoccluded when the nearest hit lies beyond it.
  if (distance > ao_distance) passes_->add_rgb(PassKind::AmbientOcclusion, Rgb(1.0f));
}

Radiance* LightPassAccounting::fold_recorded(PathState& path, PathRadiance& L) {
  const PathVertexRecord* records = path.records->data();
  const int count = path.n_records;
  if (!split_kinds_ || !recorded_from_camera_ || count < 2) {
    path.fold.fold_back(records, count, L);
    // Recorded from a later vertex: all of it scattered more than once.
    if (split_kinds_ && !recorded_from_camera_) {
      // The one kind's prefix is the pixel's (path.record_beta, path.record_grey): its pass takes
      // the pixel's increment of L.
      if (record_follows_path_) return passes_->slot(light_pass(single_kind_, false));
      add_through_kinds(path, L, false, record_live_kinds_, record_kind_beta_, record_kind_grey_);
    }
    return nullptr;
  }
  // Recorded from the camera's hit (count >= 2: something reached it along its BSDF ray). The
  // light arriving there, L_1, splits into the direct light of vertex 1's records (1 .. v, the
  // first surface after the camera's hit and the transparent surfaces crossed before it) folded
  // back through those records, and the indirect rest folded back from every record. Records
  // after v hold indirect light only, so the rest's fold is the pixel's own fold down to record
  // v + 1, and T_v of it is the pixel's too: the indirect light starts from the pixel's L there
  // instead of folding the records again. The same operations on the same floats as two
  // separate folds (fold_back of records 1 .. v with their direct light, of 1 .. count - 1 with
  // vertex 1's indirect light), so the same values; HybridFold::fold_back's order for the pixel.
  const int v = vertex1_records_;
  PathRadiance& direct = vertex1_direct_;
  PathRadiance& indirect = vertex1_indirect_;
  L.clear();
  for (int k = count - 1; k >= 1; --k) {
    if (k < count - 1) path.fold.apply(records[k].factor, L);
    if (k == v) {
      indirect = L;
      direct.clear();
    } else if (k < v) {
      path.fold.apply(records[k].factor, indirect);
      path.fold.apply(records[k].factor, direct);
    }
    if (k <= v) {
      indirect.add((*indirect_)[size_t(k - 1)]);
      direct.add((*direct_)[size_t(k - 1)]);
    }
    L.add(records[k].contribution);
  }
  if (v == 0) {  // no light at vertex 1 itself: L_1 is all indirect
    indirect = L;
    direct.clear();
  }
  path.fold.apply(records[0].factor, L);
  L.add(records[0].contribution);

  // Each kind's share of the camera hit's factor T_0 gathers the same light: converted once.
  // A hit of one kind: its share is T_0 itself, the record's factor.
  PassContributions& passes = *passes_;
  bool any_rgb = false, any_spectral = false;
  const auto first_factor = [&](int k) -> const PathFactor& { return first_from_record_ ? records[0].factor : first_factor_[k]; };
  for (uint32_t kinds = live_kinds_; kinds; kinds &= kinds - 1) {
    const int k = __builtin_ctz(kinds);
    any_rgb |= !first_factor(k).rgb.is_black();
    any_spectral |= first_factor(k).spectral.size() > 0;
  }
  for (const bool is_direct : {true, false}) {
    const PathRadiance& light = is_direct ? direct : indirect;
    // No light (no direct light at vertex 1, or a continuation ray that escaped: no indirect):
    // each kind's T_0 of it is 0, which would add nothing to a pass (its sums start at +0).
    if (light.is_black()) continue;
    path.fold.gather(light, any_rgb, any_spectral, gathered_);
    for (uint32_t kinds = live_kinds_; kinds; kinds &= kinds - 1) {
      const int k = __builtin_ctz(kinds);
      if (carries_nothing(first_factor(k))) continue;
      Radiance* r = passes.slot(light_pass(k, is_direct));
      if (!r) continue;
      PathRadiance Lk = light;
      path.fold.apply(first_factor(k), gathered_, Lk);
      path.fold.add_through_prefix(Lk, path.record_beta, path.record_grey, *r);
    }
  }
  return nullptr;
}

void LightPassAccounting::add_through_kinds(PathState& path, const PathRadiance& L, bool direct, uint8_t kinds,
                                            const Rgb (&beta)[kLobeKindCount], const float (&grey)[kLobeKindCount]) {
  // RGB(L), which every kind's RGB prefix takes: converted once.
  Rgb total;
  bool have_total = false;
  for (; kinds; kinds &= uint8_t(kinds - 1)) {
    const int k = __builtin_ctz(kinds);
    if (carries_nothing(beta[k], grey[k])) continue;
    Radiance* r = passes_->slot(light_pass(k, direct));
    if (!r) continue;
    if (!have_total && !(beta[k] - Rgb(grey[k])).is_black()) {
      total = path.fold.rgb_total(L);
      have_total = true;
    }
    path.fold.add_through_prefix(L, total, beta[k], grey[k], *r);
  }
}

}  // namespace morpho
