// The render passes beyond Combined, named, laid out and accumulated as Cycles 3.4 writes them
// (intern/cycles/blender/addon/engine.py list_render_passes; kernel/film/data_passes.h), so a
// compositor set up for Cycles reads Morpho's passes unchanged. Each pass has Blender's name
// and channel ids and one accumulation rule:
//
//   CentreSample - Cycles writes Depth, Position and the index passes from its first camera
//                  sample only, which goes through the pixel centre (init_from_camera.h: sample
//                  0 uses filter u = v = 0.5): one unfiltered value per pixel. Morpho traces one
//                  extra primary ray per pixel through the centre for them, so Combined's own
//                  samples are the same whether the passes are on or not.
//   Average      - the mean over the pixel's camera samples (Normal, UV, Vector, light passes);
//                  a miss adds 0.
//   Mist         - the mean of the mist factor, a miss counting as 1 (Cycles accumulates
//                  1 - mist, film/read.h inverts it).
//   Cryptomatte  - ranked coverage of IDs (render/cryptomatte.h).
//
// Light passes are filled by the integrator through PassContributions (render/pass_contributions.h).
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace morpho {

enum class PassKind : uint8_t {
  Depth,
  Mist,
  Position,
  Normal,
  Vector,
  UV,
  ObjectIndex,
  MaterialIndex,
  // Light passes (render/pass_contributions.h), filled by the integrator.
  DiffuseDirect,
  DiffuseIndirect,
  DiffuseColor,
  GlossyDirect,
  GlossyIndirect,
  GlossyColor,
  TransmissionDirect,
  TransmissionIndirect,
  TransmissionColor,
  Emission,
  Environment,
  AmbientOcclusion,
  CryptoObject,
  CryptoMaterial,
  CryptoAsset,
  Count
};
inline constexpr int kPassKindCount = int(PassKind::Count);
inline constexpr int kFirstLightPass = int(PassKind::DiffuseDirect);
inline constexpr int kLightPassCount = int(PassKind::AmbientOcclusion) - kFirstLightPass + 1;

enum class PassRule : uint8_t { CentreSample, Average, Mist, Cryptomatte };

struct PassInfo {
  PassKind kind;
  const char* name;         // Blender's pass name, as Cycles registers it ("Depth", "IndexOB", ...)
  const char* channel_ids;  // Blender's channel ids; their count is the pass's channel count
  PassRule rule;
  bool light = false;       // filled by the integrator (PassContributions)
  int channels() const { return int(std::string_view(channel_ids).size()); }
};

std::span<const PassInfo> pass_catalogue();
const PassInfo& pass_info(PassKind kind);
// Throws InputError naming the valid passes for an unknown name.
PassKind pass_kind_from_name(std::string_view name);

// Blender's World > Mist Pass, as Cycles reads it (blender/sync.cpp sync_film): without a world
// Cycles keeps its film defaults, start 0, depth 100, linear.
struct MistSettings {
  float start = 0.0f;
  float depth = 100.0f;
  float falloff = 1.0f;  // exponent: QUADRATIC 2, LINEAR 1, INVERSE_QUADRATIC 0.5
};

struct PassSettings {
  std::vector<PassKind> passes;  // as asked, each once
  MistSettings mist;
  int cryptomatte_levels = 6;    // View Layer > Passes > Cryptomatte > Levels (ranks per type)
  float ao_distance = 10.0f;     // World > Ambient Occlusion > Distance, the AO pass's ray length
  bool has(PassKind kind) const;
  bool any_light() const;
};

}  // namespace morpho
