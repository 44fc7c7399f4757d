#include "render/bsdf/bsdf.h"

#include "render/bsdf/bump_shadowing.h"
#include "render/bsdf/lobe_kind.h"

#include <new>
#include <type_traits>

namespace morpho {
namespace {

// f_cos += the lobe's value, and by_kind (may be null) += the same value: one evaluation for
// both (a thin film's is the costly one). Every lobe's eval adds its value once per component,
// so f_cos + (0 + v) is f_cos + v bit for bit: the light passes leave Combined unchanged.
template <class L>
void add_lobe_value(const L& lobe, Vec3 wo, Vec3 wi, ShadingContext& ctx, BsdfValue& f_cos, BsdfValue* by_kind) {
  if (!by_kind) {
    lobe.eval(wo, wi, ctx, f_cos);
    return;
  }
  BsdfValue value;
  lobe.eval(wo, wi, ctx, value);
  f_cos.add(value);
  by_kind->add(value);
}

// add_lobe_value scaled by `scale` (the bump terminator term).
template <class L>
void add_scaled_lobe_value(const L& lobe, Vec3 wo, Vec3 wi, ShadingContext& ctx, BsdfValue& f_cos, BsdfValue* by_kind,
                           float scale) {
  BsdfValue value;
  lobe.eval(wo, wi, ctx, value);
  value.scale(scale);
  f_cos.add(value);
  if (by_kind) by_kind->add(value);
}

}  // namespace

float Bsdf::bump_term(uint8_t flags, Vec3 wi, bool reflect) const {
  if (!bumped_ || !(flags & kLobeDiffuse)) return 1.0f;
  return bump_shadowing_term(reflect ? smooth_ : -smooth_, frame_.n, wi);
}

uint8_t lobe_flags(const Lobe& lobe) {
  return std::visit([](const auto& l) { return l.flags(); }, lobe);
}

LobeDomain lobe_domain(const Lobe& lobe) {
  return std::visit([](const auto& l) { return l.domain(); }, lobe);
}

static_assert(std::is_trivially_copyable_v<Lobe> && std::is_trivially_destructible_v<Lobe>,
              "Bsdf keeps its lobes in raw slots (bsdf.h): a lobe must be copyable as bytes");

void Bsdf::add(const Lobe& lobe) {
  if (count_ >= kMaxLobes) return;
  std::visit([&](const auto& l) { note_type<std::decay_t<decltype(l)>>(count_); }, lobe);
  new (&lobes_[count_++].lobe) Lobe(lobe);
  note(lobe_flags(lobe), lobe_domain(lobe));
}

void Bsdf::prepare_mixture(Vec3 wo_world, ShadingContext& ctx) {
  const Vec3 wo = frame_.to_local(wo_world);
  float total = 0.0f;
  for (int i = 0; i < count_; ++i) {
    const float w = std::visit([&](const auto& l) { return l.sample_weight(wo, ctx); }, lobes_[i].lobe);
    probability_[i] = std::isfinite(w) && w > 0.0f ? w : 0.0f;
    total += probability_[i];
  }
  for (int i = 0; i < count_; ++i) probability_[i] = total > 0.0f ? probability_[i] / total : 1.0f / float(count_);
}

template <class L>
void Bsdf::eval_lobe(const L& l, int i, Vec3 wo, Vec3 wi, Vec3 wi_world, bool reflect, ShadingContext& ctx, BsdfValue& f_cos,
                     float& pdf, BsdfValue* by_kind) const {
  const uint8_t flags = l.flags();
  if (flags & kLobeSpecular) return;
  if (reflect ? !(flags & kLobeReflection) || wi.z <= 0.0f : !(flags & kLobeTransmission) || wi.z >= 0.0f) return;
  BsdfValue* kind = by_kind ? &by_kind[int(lobe_kind(flags, !reflect))] : nullptr;
  if (bumped_ && (flags & kLobeDiffuse)) {
    add_scaled_lobe_value(l, wo, wi, ctx, f_cos, kind, bump_term(flags, wi_world, reflect));
  } else {
    add_lobe_value(l, wo, wi, ctx, f_cos, kind);
  }
  pdf += probability_[i] * l.pdf(wo, wi);
}

void Bsdf::eval(Vec3 wo_world, Vec3 wi_world, ShadingContext& ctx, BsdfValue& f_cos, float& pdf, BsdfValue* by_kind) const {
  pdf = 0.0f;
  const Vec3 wo = frame_.to_local(wo_world), wi = frame_.to_local(wi_world);
  const bool reflect = dot(wi_world, ng_) > 0.0f;  // ng faces wo
  if (wo.z <= 0.0f) return;
  // Most hits have one diffuse or one GGX lobe: the same code for it without the visit (the
  // dispatch and its closure were ~60 of a diffuse hit's ~180 instructions here).
  if (count_ == 1) {
    if (const auto* l = std::get_if<LambertLobe>(&lobes_[0].lobe)) return eval_lobe(*l, 0, wo, wi, wi_world, reflect, ctx, f_cos, pdf, by_kind);
    if (const auto* l = std::get_if<GlossyLobe>(&lobes_[0].lobe)) return eval_lobe(*l, 0, wo, wi, wi_world, reflect, ctx, f_cos, pdf, by_kind);
  }
  for (int i = 0; i < count_; ++i) {
    std::visit([&](const auto& l) { eval_lobe(l, i, wo, wi, wi_world, reflect, ctx, f_cos, pdf, by_kind); }, lobes_[i].lobe);
  }
}

bool Bsdf::sample(Vec3 wo_world, float u_lobe, float u_component, Vec2 u, ShadingContext& ctx, BsdfSample& s,
                  BsdfValue& f_cos, BsdfValue* by_kind) const {
  s.cosine_reflection = false;
  if (count_ == 0) return false;
  const Vec3 wo = frame_.to_local(wo_world);
  if (wo.z <= 0.0f) return false;
  // The lobe whose probability interval holds u_lobe.
  int chosen = count_ - 1;
  float cdf = 0.0f;
  for (int i = 0; i < count_; ++i) {
    cdf += probability_[i];
    if (u_lobe < cdf) {
      chosen = i;
      break;
    }
  }
  if (!(probability_[chosen] > 0.0f)) return false;
  s.cosine_reflection = (cosine_lobes_ >> chosen) & 1u;
  LobeSample ls;
  bool ok;
  // One diffuse or one GGX lobe (most hits): the same call without the visit.
  if (const auto* l = count_ == 1 ? std::get_if<LambertLobe>(&lobes_[0].lobe) : nullptr) {
    ok = l->sample(wo, u_component, u, ctx, ls, f_cos);
  } else if (const auto* g = count_ == 1 ? std::get_if<GlossyLobe>(&lobes_[0].lobe) : nullptr) {
    ok = g->sample(wo, u_component, u, ctx, ls, f_cos);
  } else {
    ok = std::visit([&](const auto& l) { return l.sample(wo, u_component, u, ctx, ls, f_cos); }, lobes_[chosen].lobe);
  }
  if (!ok || !(ls.pdf > 0.0f)) return false;
  s.wi = frame_.to_world(ls.wi);
  s.flags = ls.flags;
  if (bumped_ && (ls.flags & kLobeDiffuse)) f_cos.scale(bump_term(ls.flags, s.wi, (ls.flags & kLobeReflection) != 0));
  if (by_kind) by_kind[int(lobe_kind(ls.flags))].add(f_cos);  // the chosen lobe's value alone
  const bool above = dot(s.wi, ng_) > 0.0f;
  if (s.delta()) {
    // A specular reflection below the geometric surface (bumpy shading normals): reflect about
    // the geometric normal instead, as the Whitted integrator does.
    if ((ls.flags & kLobeReflection) && !above) s.wi = reflect(wo_world, ng_);
    if ((ls.flags & kLobeTransmission) && above) return false;
    s.pdf = ls.pdf * probability_[chosen];
    return true;
  }
  if (above != ((ls.flags & kLobeReflection) != 0)) return false;  // shading and geometric sides disagree
  // The other non-delta lobes towards the same direction, and the mixture density.
  s.pdf = probability_[chosen] * ls.pdf;
  if (count_ == 1) return s.pdf > 0.0f;
  for (int i = 0; i < count_; ++i) {
    if (i == chosen) continue;
    std::visit(
        [&](const auto& l) {
          const uint8_t flags = l.flags();
          if (flags & kLobeSpecular) return;
          if (above ? !(flags & kLobeReflection) || ls.wi.z <= 0.0f : !(flags & kLobeTransmission) || ls.wi.z >= 0.0f) return;
          BsdfValue* kind = by_kind ? &by_kind[int(lobe_kind(flags, !above))] : nullptr;
          if (bumped_ && (flags & kLobeDiffuse)) {
            add_scaled_lobe_value(l, wo, ls.wi, ctx, f_cos, kind, bump_term(flags, s.wi, above));
          } else {
            add_lobe_value(l, wo, ls.wi, ctx, f_cos, kind);
          }
          s.pdf += probability_[i] * l.pdf(wo, ls.wi);
        },
        lobes_[i].lobe);
  }
  return s.pdf > 0.0f;
}

}  // namespace morpho
