#include "render/passes.h"

#include <algorithm>
#include <array>

#include "base/error.h"

namespace morpho {
namespace {

using R = PassRule;
using K = PassKind;

// Names, channels and the order of Cycles 3.4's list_render_passes (which has no Shadow pass:
// Cycles X dropped it; its Shadow Catcher is a different feature). Cryptomatte types are one
// entry each here; the film writes <name>00, <name>01, ... of four channels ("rgba": id,
// coverage, id, coverage) per pair of levels.
constexpr std::array<PassInfo, kPassKindCount> kCatalogue{{
    {K::Depth, "Depth", "Z", R::CentreSample},
    {K::Mist, "Mist", "Z", R::Mist},
    {K::Position, "Position", "XYZ", R::CentreSample},
    {K::Normal, "Normal", "XYZ", R::Average},
    {K::Vector, "Vector", "XYZW", R::Average},
    {K::UV, "UV", "UVA", R::Average},
    {K::ObjectIndex, "IndexOB", "X", R::CentreSample},
    {K::MaterialIndex, "IndexMA", "X", R::CentreSample},
    {K::DiffuseDirect, "DiffDir", "RGB", R::Average, true},
    {K::DiffuseIndirect, "DiffInd", "RGB", R::Average, true},
    {K::DiffuseColor, "DiffCol", "RGB", R::Average, true},
    {K::GlossyDirect, "GlossDir", "RGB", R::Average, true},
    {K::GlossyIndirect, "GlossInd", "RGB", R::Average, true},
    {K::GlossyColor, "GlossCol", "RGB", R::Average, true},
    {K::TransmissionDirect, "TransDir", "RGB", R::Average, true},
    {K::TransmissionIndirect, "TransInd", "RGB", R::Average, true},
    {K::TransmissionColor, "TransCol", "RGB", R::Average, true},
    {K::Emission, "Emit", "RGB", R::Average, true},
    {K::Environment, "Env", "RGB", R::Average, true},
    {K::AmbientOcclusion, "AO", "RGB", R::Average, true},
    {K::CryptoObject, "CryptoObject", "rgba", R::Cryptomatte},
    {K::CryptoMaterial, "CryptoMaterial", "rgba", R::Cryptomatte},
    {K::CryptoAsset, "CryptoAsset", "rgba", R::Cryptomatte},
}};

constexpr bool catalogue_in_enum_order() {
  for (int i = 0; i < kPassKindCount; ++i)
    if (int(kCatalogue[size_t(i)].kind) != i) return false;
  return true;
}
static_assert(catalogue_in_enum_order(), "kCatalogue must list the passes in PassKind order");

}  // namespace

std::span<const PassInfo> pass_catalogue() { return kCatalogue; }

const PassInfo& pass_info(PassKind kind) { return kCatalogue[size_t(kind)]; }

PassKind pass_kind_from_name(std::string_view name) {
  for (const PassInfo& info : kCatalogue)
    if (name == info.name) return info.kind;
  std::string valid;
  for (const PassInfo& info : kCatalogue) valid += std::string(valid.empty() ? "" : ", ") + info.name;
  throw InputError("unknown pass '" + std::string(name) + "' (passes: " + valid + ")");
}

bool PassSettings::has(PassKind kind) const { return std::find(passes.begin(), passes.end(), kind) != passes.end(); }

bool PassSettings::any_light() const {
  return std::any_of(passes.begin(), passes.end(), [](PassKind k) { return pass_info(k).light; });
}

}  // namespace morpho
