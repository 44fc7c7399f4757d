// The BSDF at one shading point (pbrt-v4's BSDF): a small fixed-capacity list of lobes with
// concrete parameters and the shading frame. The integrators see only this; bsdf_at.h builds it
// from a material (today from the elements' constants, later from a node program per point).
//
// Sampling picks a lobe with probability proportional to its estimated albedo at wo, samples a
// direction from it and, for a non-delta lobe, evaluates every non-delta lobe there: the weight
// is sum_i f_i cos / sum_i p_i pdf_i (the one-sample mixture of Cycles' multi-closure sampling).
#pragma once

#include <new>
#include <type_traits>
#include <variant>

#include "render/bsdf/anisotropic_glossy.h"
#include "render/bsdf/clearcoat.h"
#include "render/bsdf/dielectric.h"
#include "render/bsdf/dispersive_dielectric.h"
#include "render/bsdf/glossy.h"
#include "render/bsdf/lambert.h"
#include "render/bsdf/mirror.h"
#include "render/bsdf/principled_diffuse.h"
#include "render/bsdf/principled_glass.h"
#include "render/bsdf/sheen.h"
#include "render/bsdf/thin_film.h"
#include "render/bsdf/translucent.h"

namespace morpho {

using Lobe = std::variant<LambertLobe, GlossyLobe, MirrorLobe, DielectricLobe, DispersiveDielectricLobe, ThinFilmLobe,
                         PrincipledDiffuseLobe, SheenLobe, TranslucentLobe, ClearcoatLobe,
                         PrincipledGlassLobe, AnisotropicGlossyLobe>;

// A sampled direction of the whole BSDF, in world space.
struct BsdfSample {
  Vec3 wi;
  float pdf = 0.0f;      // mixture density (solid angle), or the discrete probability of a delta event
  uint8_t flags = 0;     // the sampled event (LobeFlags)
  // The lobe chosen was a diffuse-type reflection lobe (Lambert, Burley's diffuse, sheen): wi is
  // a cosine-weighted direction about the shading normal, set even when sample() then fails
  // because wi lies below the geometric surface. The AO pass shares such a ray
  // (integrators/light_pass_accounting.h).
  bool cosine_reflection = false;
  bool delta() const { return (flags & kLobeSpecular) != 0; }
};

class Bsdf {
 public:
  static constexpr int kMaxLobes = 8;

  Bsdf() = default;
  Bsdf(Vec3 ns, Vec3 ng) : frame_(Frame::from_normal(ns)), ng_(ng) {}
  // The frame of (ns, ng) with the lobes of `lobes` (added in its order, with their flags and
  // domains): what adding the same lobes to Bsdf(ns, ng) gives. For a material whose lobes are
  // the same at every hit (bsdf_at.h, constant_lobes), built once per render.
  Bsdf(Vec3 ns, Vec3 ng, const Bsdf& lobes)
      : count_(lobes.count_), non_delta_(lobes.non_delta_), delta_(lobes.delta_), spectral_(lobes.spectral_),
        one_event_(lobes.one_event_), cosine_lobes_(lobes.cosine_lobes_), frame_(Frame::from_normal(ns)), ng_(ng) {
    // Most BSDFs have one lobe: copied as its 64 bytes, not through a memcpy call for the loop.
    if (count_ > 0) new (&lobes_[0].lobe) Lobe(lobes.lobes_[0].lobe);
    for (int i = 1; i < count_; ++i) new (&lobes_[i].lobe) Lobe(lobes.lobes_[i].lobe);
  }

  // The smooth shading normal when a Normal Map or Bump bent the frame's: diffuse lobes then take
  // Cycles' bump terminator term (bump_shadowing.h).
  void set_smooth_normal(Vec3 smooth) {
    smooth_ = smooth;
    bumped_ = true;
  }
  // Lobes beyond kMaxLobes are dropped (a material has a handful of elements).
  void add(const Lobe& lobe);
  // The same for a lobe of a known type (bsdf_at's): built in its slot, no Lobe temporary
  // copied in and no visit for its flags and domain.
  template <class L>
  void add(const L& lobe) {
    if (count_ >= kMaxLobes) return;
    note_type<L>(count_);
    new (&lobes_[count_++].lobe) Lobe(std::in_place_type<L>, lobe);
    note(lobe.flags(), lobe.domain());
  }
  // Computes the lobe selection probabilities for this wo; call after the last add(). One lobe
  // (most hits) is chosen with probability 1, here without a call.
  void prepare(Vec3 wo, ShadingContext& ctx) {
    if (count_ == 1) {
      probability_[0] = 1.0f;
      return;
    }
    prepare_mixture(wo, ctx);
  }

  int lobe_count() const { return count_; }
  // One diffuse or one GGX lobe: sample() then reads neither u_lobe (one lobe to choose) nor
  // u_component (one component), so the path loop need not draw them.
  bool samples_one_event() const { return one_event_; }
  const Lobe& lobe(int i) const { return lobes_[i].lobe; }
  bool empty() const { return count_ == 0; }
  bool has_non_delta() const { return non_delta_; }
  bool has_delta() const { return delta_; }
  bool has_spectral() const { return spectral_; }
  const Frame& frame() const { return frame_; }
  Vec3 ng() const { return ng_; }

  // f_cos summed over the non-delta lobes that scatter wo into wi (reflection lobes when both lie
  // on the geometric normal's side, transmission lobes when they do not), and the mixture pdf.
  // by_kind (the light passes; null otherwise): f_cos split by the kind of each lobe's event,
  // indexed by LobeKind (render/bsdf/lobe_kind.h), added to what the caller cleared; each lobe
  // is evaluated once more for it, so f_cos is the same with or without.
  void eval(Vec3 wo, Vec3 wi, ShadingContext& ctx, BsdfValue& f_cos, float& pdf, BsdfValue* by_kind = nullptr) const;
  // u_lobe picks the lobe, u_component an event inside it (reflect or refract), u the direction.
  // On success f_cos / s.pdf is the sample's weight. False: no valid direction (the path ends).
  // f_cos and by_kind (as for eval) must come in cleared.
  bool sample(Vec3 wo, float u_lobe, float u_component, Vec2 u, ShadingContext& ctx, BsdfSample& s,
              BsdfValue& f_cos, BsdfValue* by_kind = nullptr) const;

 private:
  // Storage for kMaxLobes lobes of which the first count_ exist: a BSDF is built at every path
  // vertex and most have one lobe, so the other slots are never constructed (eight variants
  // default-constructed were ~3 % of a diffuse room's render). Every lobe is trivially copyable
  // and destructible (asserted in bsdf.cpp), so copying a Bsdf copies the bytes.
  union LobeSlot {
    LobeSlot() {}
    Lobe lobe;
  };
  LobeSlot lobes_[kMaxLobes];
  float probability_[kMaxLobes] = {};
  int count_ = 0;
  bool non_delta_ = false, delta_ = false, spectral_ = false, bumped_ = false;
  // Type facts noted when each lobe is added (so sample() and the path loop test a flag, not the
  // variant's index, at every vertex): one_event_, the BSDF is one Lambert or one GGX lobe
  // (samples_one_event); cosine_lobes_ bit i, lobe i is a diffuse-type reflection lobe
  // (BsdfSample::cosine_reflection).
  bool one_event_ = false;
  uint8_t cosine_lobes_ = 0;
  Frame frame_{};
  Vec3 ng_, smooth_;
  template <class L>
  void note_type(int index) {
    if constexpr (std::is_same_v<L, LambertLobe> || std::is_same_v<L, PrincipledDiffuseLobe> || std::is_same_v<L, SheenLobe>) {
      cosine_lobes_ = uint8_t(cosine_lobes_ | (1u << index));
    }
    one_event_ = index == 0 && (std::is_same_v<L, LambertLobe> || std::is_same_v<L, GlossyLobe>);
  }
  void note(uint8_t flags, LobeDomain domain) {
    if (flags & kLobeSpecular) delta_ = true;
    else non_delta_ = true;
    if (domain == LobeDomain::Spectral) spectral_ = true;
  }
  void prepare_mixture(Vec3 wo, ShadingContext& ctx);
  // One lobe's share of eval(): its f_cos where it scatters wo into wi, and probability_[i] times its pdf.
  template <class L>
  void eval_lobe(const L& l, int i, Vec3 wo, Vec3 wi, Vec3 wi_world, bool reflect, ShadingContext& ctx, BsdfValue& f_cos,
                 float& pdf, BsdfValue* by_kind) const;
  // The bump terminator term for a lobe with these flags towards wi (world), 1 when it has none.
  float bump_term(uint8_t flags, Vec3 wi, bool reflect) const;
};

// Flags and domain of a lobe without knowing its type.
uint8_t lobe_flags(const Lobe& lobe);
LobeDomain lobe_domain(const Lobe& lobe);

}  // namespace morpho
