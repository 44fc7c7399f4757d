#include "shading/material_inputs.h"

#include <algorithm>
#include <cmath>
#include <optional>

#include "base/error.h"
#include "shading/op_normal.h"

namespace morpho {
namespace {

Tint* tint_of(Element& element) {
  return std::visit(
      [](auto& e) -> Tint* {
        using T = std::decay_t<decltype(e)>;
        if constexpr (std::is_same_v<T, DiffuseElement>) return &e.albedo;
        else if constexpr (std::is_same_v<T, EmissionElement>) return &e.radiance;
        else return &e.tint;
      },
      element);
}

const Tint* tint_of(const Element& element) { return tint_of(const_cast<Element&>(element)); }

float* alpha_of(Element& element) {
  if (auto* g = std::get_if<GlossyElement>(&element)) return &g->alpha;
  if (auto* f = std::get_if<FilmElement>(&element)) return &f->alpha;
  if (auto* c = std::get_if<ClearcoatElement>(&element)) return &c->alpha;
  return nullptr;
}

float finite_non_negative(float v) { return std::isfinite(v) && v > 0.0f ? v : 0.0f; }
float finite(float v) { return std::isfinite(v) ? v : 0.0f; }

// Directions (tangent, clearcoat normal) are read per hit: a constant one still needs the hit's
// incoming direction (the normal) and is cheap to carry.
bool per_hit_only(BoundField field) { return field == BoundField::Tangent || field == BoundField::Normal; }

// A direction binding (a tangent, a coat normal), written at every hit: it needs the hit's
// globals and a normalisation, so it has no BoundTarget value kind (BoundTarget::Kind::Direction).
void apply_direction(Element& element, const InputBinding& b, const float* stack, const ShaderGlobals* ctx) {
  switch (b.field) {
    case BoundField::Tangent: {
      auto* glossy = std::get_if<GlossyElement>(&element);
      if (glossy == nullptr) break;
      const Vec3 t(stack[b.slot], stack[b.slot + 1], stack[b.slot + 2]);
      const float len = length(t);
      glossy->has_tangent = std::isfinite(len) && len > 0.0f;
      if (glossy->has_tangent) glossy->tangent = t / len;
      break;
    }
    case BoundField::Normal: {
      auto& coat = std::get<ClearcoatElement>(element);
      const Vec3 n(stack[b.slot], stack[b.slot + 1], stack[b.slot + 2]);
      const float len = length(n);
      coat.has_normal = ctx != nullptr && std::isfinite(len) && len > 0.0f;
      // As Cycles' principled closure: a coat normal that would reflect below the surface is
      // tilted back (ensure_valid_reflection).
      if (coat.has_normal) coat.normal = ensure_valid_reflection(ctx->ng, ctx->incoming, n / len);
      break;
    }
    default:
      break;
  }
}

// Authored scales of weight-bound elements, before the per-hit factor (stored in the element's
// tint scale, so per-hit multiplication must start from the material's, not from the last hit's).
float authored_scale(const Material& material, const InputBinding& b) { return tint_of(material.elements[b.element])->scale; }

// `b` resolved against `element`: the field it writes and the clamp it takes for this element's
// kind, the one place that says so (write_target applies it, per hit and when a constant binding
// is folded). A binding that means nothing on this kind (an anisotropy, rotation or IOR on an
// element that is not glossy) has no target. `authored` is the element's own tint scale (Weight).
std::optional<BoundTarget> bound_target(Element& element, const InputBinding& b, uint32_t index, float authored) {
  using Kind = BoundTarget::Kind;
  BoundTarget t;
  t.slot = b.slot;
  t.binding = index;
  auto* glossy = std::get_if<GlossyElement>(&element);
  switch (b.field) {
    case BoundField::Color:
      t.kind = std::holds_alternative<EmissionElement>(element) ? Kind::EmissionColor : Kind::ReflectanceColor;
      t.rgb = &tint_of(element)->rgb;
      return t;
    case BoundField::Weight:
      t.kind = Kind::Weight;
      t.value = &tint_of(element)->scale;
      t.authored_scale = authored;
      return t;
    case BoundField::Roughness:
      if (auto* d = std::get_if<DiffuseElement>(&element)) {
        t.kind = Kind::DiffuseRoughness;
        t.value = &d->roughness;
      } else {
        t.kind = Kind::GlossyAlpha;
        t.value = alpha_of(element);
      }
      return t;
    case BoundField::ThicknessScale:
      t.kind = Kind::ThicknessScale;
      t.value = &std::get<FilmElement>(element).thickness_scale;
      return t;
    // A glossy element smoother than GGX became a mirror when its material was finalized (its
    // roughness constant, below kMinGlossyAlpha): isotropic, without a tangent, with its IOR.
    case BoundField::Anisotropy:
      if (glossy == nullptr) return std::nullopt;
      t.kind = Kind::Anisotropy;
      t.value = &glossy->anisotropy;
      return t;
    case BoundField::Ior:
      if (glossy != nullptr) t.value = &glossy->ior;
      else if (auto* mirror = std::get_if<MirrorElement>(&element)) t.value = &mirror->ior;
      else return std::nullopt;
      t.kind = Kind::Ior;
      return t;
    case BoundField::Clearcoat:
      t.kind = Kind::Clearcoat;
      t.value = &std::get<ClearcoatElement>(element).coat;
      return t;
    case BoundField::Rotation:
      if (glossy == nullptr) return std::nullopt;
      t.kind = Kind::Rotation;
      t.value = &glossy->rotation;
      return t;
    case BoundField::Tangent:
    case BoundField::Normal:
      t.kind = Kind::Direction;
      return t;
  }
  return std::nullopt;
}

// The target's field from the binding's slot, clamped as its kind says (Burley's roughness is
// Blender's, not squared; a glossy alpha stays a lobe, near-mirrors very sharp GGX; a thickness
// scale as the description's "thickness_scale", bindings/spectrum_desc.cpp: 0 .. 1000; as in
// Cycles, a node-computed emission colour may be negative, reflectances stay physical).
void write_target(const BoundTarget& t, const float* stack, Material& m, const MaterialProgram* inputs, const ShaderGlobals* ctx) {
  using Kind = BoundTarget::Kind;
  const float* x = stack + t.slot;
  switch (t.kind) {
    case Kind::ReflectanceColor: *t.rgb = Rgb(finite_non_negative(x[0]), finite_non_negative(x[1]), finite_non_negative(x[2])); break;
    case Kind::EmissionColor: *t.rgb = Rgb(finite(x[0]), finite(x[1]), finite(x[2])); break;
    case Kind::Weight: *t.value = t.authored_scale * finite_non_negative(x[0]); break;
    case Kind::DiffuseRoughness: *t.value = clamp(finite_non_negative(x[0]), 0.0f, 1.0f); break;
    case Kind::GlossyAlpha: {
      const float r = clamp(finite_non_negative(x[0]), 0.0f, 1.0f);
      *t.value = std::max(r * r, kMinGlossyAlpha);
      break;
    }
    case Kind::ThicknessScale: *t.value = std::min(finite_non_negative(x[0]), 1e3f); break;
    case Kind::Anisotropy: *t.value = clamp(finite_non_negative(x[0]), 0.0f, 1.0f); break;
    case Kind::Ior: *t.value = clamp(finite(x[0]), 1e-5f, 1e3f); break;
    case Kind::Clearcoat: *t.value = finite_non_negative(x[0]); break;
    case Kind::Rotation: *t.value = finite(x[0]); break;
    case Kind::Direction: {
      const InputBinding& b = inputs->bindings[t.binding];
      apply_direction(m.elements[b.element], b, stack, ctx);
      break;
    }
  }
}

// The scratch's copy of `material` (PerHitMaterial): copied when the scratch has none of this
// material and stamp, else the last hit's, whose unbound fields are the material's and whose
// bound fields the caller overwrites. Every bound field is written at every hit
// (a tangent or coat normal without a length keeps its last value, unread: has_tangent and
// has_normal are false), and finalize() turns no element of it into another kind (a bound
// roughness stays >= kMinGlossyAlpha), so the result is the copy a fresh one would give.
PerHitMaterial& per_hit_material(const Material& material, ShadingScratch& scratch) {
  const size_t index = size_t(std::max(material.id, -1) + 1);
  if (scratch.per_material.size() <= index) scratch.per_material.resize(index + 1);
  std::unique_ptr<PerHitMaterial>& entry = scratch.per_material[index];
  if (!entry) entry = std::make_unique<PerHitMaterial>();
  const MaterialProgram* inputs = material.program.get();
  if (entry->source == &material && entry->program == inputs && entry->stamp == material.shading_stamp && material.shading_stamp != 0) {
    return *entry;
  }
  Material& m = entry->material;
  m.elements = material.elements;  // reuses the scratch's capacity
  // The bindings change nothing finalize derives unless refinalize: the material's own values.
  m.copy_derived_from(material);
  m.id = material.id;  // its spectral emission and scene tables stay the material's
  m.emission_per_hit = true;
  entry->source = &material;
  entry->program = inputs;
  entry->stamp = material.shading_stamp;
  // Element addresses stay while the copy does (finalize changes no element's kind, nor their
  // number): the targets are made with the copy.
  entry->targets.clear();
  for (uint32_t k = 0; k < inputs->bindings.size(); ++k) {
    const InputBinding& b = inputs->bindings[k];
    if (auto t = bound_target(m.elements[b.element], b, k, authored_scale(material, b))) entry->targets.push_back(*t);
  }
  const std::span<const float> initial = inputs->program->initial_stack();
  if (inputs->program->keeps_stack()) entry->stack.assign(initial.begin(), initial.end());
  else entry->stack.clear();
  return *entry;
}

}  // namespace

void attach_material_program(Material& material, MaterialProgram inputs) {
  const ShaderProgram& program = *inputs.program;
  const std::string what = "material '" + material.name + "'";
  auto varies = [&](int32_t slot, int width) {
    for (int w = 0; w < width; ++w) {
      if (!program.is_constant(slot + w)) return true;
    }
    return false;
  };
  std::vector<InputBinding> varying;
  for (const InputBinding& b : inputs.bindings) {
    if (b.element >= material.elements.size()) throw InputError(what + ": an input binds element " + std::to_string(b.element) + " of " + std::to_string(material.elements.size()));
    const int width = bound_width(b.field);
    if (b.slot < 0 || size_t(b.slot) + size_t(width) > program.slot_count()) throw InputError(what + ": an input binds slot " + std::to_string(b.slot) + " out of range");
    Element& element = material.elements[b.element];
    const auto* diffuse = std::get_if<DiffuseElement>(&element);
    const bool burley = diffuse && diffuse->model == DiffuseModel::PrincipledBurley;
    if (b.field == BoundField::Roughness && alpha_of(element) == nullptr && !burley) {
      throw InputError(what + ": roughness is bound on an element without roughness");
    }
    if (b.field == BoundField::ThicknessScale && !std::holds_alternative<FilmElement>(element)) {
      throw InputError(what + ": thickness_scale is bound on an element that is not a thin film");
    }
    if (b.field == BoundField::Roughness && !burley) *alpha_of(element) = std::max(*alpha_of(element), kMinGlossyAlpha);  // keep it a lobe
    const bool glossy_field = b.field == BoundField::Anisotropy || b.field == BoundField::Rotation ||
                              b.field == BoundField::Tangent || b.field == BoundField::Ior;
    if (glossy_field && !std::holds_alternative<GlossyElement>(element)) {
      throw InputError(what + ": an anisotropy, rotation, tangent or ior input is bound on an element that is not glossy");
    }
    if ((b.field == BoundField::Normal || b.field == BoundField::Clearcoat) &&
        !std::holds_alternative<ClearcoatElement>(element)) {
      throw InputError(what + ": a normal or clearcoat input is bound on an element that is not a clearcoat");
    }
    if (per_hit_only(b.field) || varies(b.slot, width)) {
      varying.push_back(b);
      continue;
    }
    std::vector<float> values(program.slot_count() + 4);
    for (size_t s = 0; s < program.slot_count(); ++s) values[s] = program.initial_value(int32_t(s));
    // per_hit_only bindings (directions) went to `varying`: every one left has a value kind.
    if (auto t = bound_target(element, b, 0, tint_of(element)->scale)) write_target(*t, values.data(), material, nullptr, nullptr);
  }
  if (inputs.normal_slot >= 0 && (size_t(inputs.normal_slot) + 3 > program.slot_count())) {
    throw InputError(what + ": the normal input's slot is out of range");
  }
  const bool normal_varies = inputs.normal_slot >= 0 && varies(inputs.normal_slot, 3);
  inputs.refinalize = std::any_of(varying.begin(), varying.end(), [&](const InputBinding& b) {
    const Element& element = material.elements[b.element];
    const bool emits_or_passes = std::holds_alternative<EmissionElement>(element) || std::holds_alternative<TransparentElement>(element);
    return b.field == BoundField::Roughness || ((b.field == BoundField::Color || b.field == BoundField::Weight) && emits_or_passes);
  });
  inputs.bindings = std::move(varying);
  if (!normal_varies) inputs.normal_slot = -1;
  material.program.reset();
  if (!inputs.bindings.empty() || normal_varies) material.program = std::make_shared<const MaterialProgram>(std::move(inputs));
  material.finalize();  // the constant bindings' values in what it derives (the per-hit copy may reuse them)
  material.shading_stamp = new_shading_stamp();  // a scratch's per-hit copy of it is stale
}

namespace {

// The first depths' scratches, as plain pointers: a thread_local of a trivial type needs no
// initialisation guard or wrapper call, so a hit's look-up is the TLS address and one load (the
// owning vector's thread_local costs ~35 instructions a call beside __tls_get_addr: callgrind,
// the textured room, once per shaded hit).
constexpr size_t kCachedDepths = 8;
thread_local ShadingScratch* cached_scratch[kCachedDepths];

[[gnu::noinline]] ShadingScratch& owned_scratch(size_t d) {
  thread_local std::vector<std::unique_ptr<ShadingScratch>> per_depth;
  while (per_depth.size() <= d) per_depth.push_back(std::make_unique<ShadingScratch>());
  if (d < kCachedDepths) cached_scratch[d] = per_depth[d].get();
  return *per_depth[d];
}

}  // namespace

ShadingScratch& shading_scratch(int depth) {
  const size_t d = size_t(std::max(depth, 0));
  if (d < kCachedDepths) {
    if (ShadingScratch* s = cached_scratch[d]) return *s;
  }
  return owned_scratch(d);
}

ShadingInputs evaluate_material_inputs(const Material& material, const ShaderGlobals& ctx, ShadingScratch& scratch) {
  ShadingInputs out;
  out.material = &material;
  if (!material.program) return out;
  const MaterialProgram& inputs = *material.program;
  const ShaderProgram& program = *inputs.program;
  PerHitMaterial& entry = per_hit_material(material, scratch);
  float* stack = entry.stack.data();
  if (program.keeps_stack()) {
    program.evaluate_kept(ctx, stack);
  } else {
    if (scratch.stack.size() < program.stack_size()) scratch.stack.resize(program.stack_size());
    stack = scratch.stack.data();
    program.evaluate(ctx, stack);
  }
  Material& m = entry.material;
  for (const BoundTarget& t : entry.targets) write_target(t, stack, m, &inputs, &ctx);
  if (inputs.refinalize) m.finalize();
  out.material = &m;

  if (inputs.normal_slot >= 0) {
    const float* n = stack + inputs.normal_slot;
    const Vec3 normal(n[0], n[1], n[2]);
    const float len = length(normal);
    if (std::isfinite(len) && len > 0.0f) {
      // As Cycles' closures do: a normal that would reflect below the surface is tilted back.
      out.normal = ensure_valid_reflection(ctx.ng, ctx.incoming, normal / len);
      out.has_normal = true;
    }
  }
  return out;
}

Rgb evaluate_world_program(const ShaderProgram& program, int32_t radiance_slot, const ShaderGlobals& ctx,
                           ShadingScratch& scratch) {
  if (scratch.stack.size() < program.stack_size()) scratch.stack.resize(program.stack_size());
  program.evaluate(ctx, scratch.stack.data());
  const float* c = scratch.stack.data() + radiance_slot;
  return {finite_non_negative(c[0]), finite_non_negative(c[1]), finite_non_negative(c[2])};
}

}  // namespace morpho
