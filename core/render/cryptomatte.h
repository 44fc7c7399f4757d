// Cryptomatte (Friedman and Jones 2015, "Cryptomatte: Automatic ID Matte Generation"; spec v1.2
// at github.com/Psyop/Cryptomatte): per pixel, the IDs of the objects (materials, assets) it
// sees, ranked by the fraction of the pixel they cover. An ID is the MurmurHash3_x86_32 (seed 0)
// of the name, stored in a float32 channel with the bits reinterpreted ("uint32_to_float32"),
// its exponent kept away from 0 and 255 so the float is never denormal, Inf or NaN. Cycles and
// Blender's Cryptomatte node use exactly this, so Blender decodes Morpho's passes.
//
// Layout of the passes (as Cycles writes them): <Type>00, <Type>01, ... each four channels
// (id, coverage, id, coverage) of two ranks, highest coverage first; levels (ranks) per type
// rounded up to pairs.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace morpho {

uint32_t murmur_hash3_32(std::string_view data, uint32_t seed = 0);
// The float a Cryptomatte channel stores for a hash (spec: "uint32_to_float32").
float cryptomatte_float_from_hash(uint32_t hash);
inline float cryptomatte_id(std::string_view name) { return cryptomatte_float_from_hash(murmur_hash3_32(name)); }

// The manifest metadata: a JSON object {"name": "<8 hex digits of the hash>", ...}, names
// sorted and JSON-escaped, each name once.
std::string cryptomatte_manifest(std::vector<std::string> names);
// EXR metadata key prefix of a layer (spec: "cryptomatte/<first 7 hex digits of the layer
// name's hash>/"), e.g. for "ViewLayer.CryptoObject".
std::string cryptomatte_metadata_prefix(std::string_view layer_name);

inline constexpr int kMaxCryptomatteLevels = 16;  // Blender's limit (pass_cryptomatte_depth)

// Ranked coverage of one pixel, in place in the passes that hold it: rank r is the pair
// (id, coverage) at level[r / 2] + 2 * (r % 2), so the accumulation buffers are the output
// passes (no second frame-sized buffer to fault in). An empty rank has id 0 (no hash maps to
// float 0: its exponent is at least 1).
struct CryptomattePixel {
  float* level[kMaxCryptomatteLevels / 2] = {};  // this pixel's 4 floats in each pass
  int ranks = 0;
  float* rank(int r) const { return level[r >> 1] + 2 * (r & 1); }
};

// Adds weight to id's rank. The pixel keeps the first `ranks` different IDs it meets; the
// weight of later ones is dropped (Cycles adds it to the last rank instead, under the wrong ID).
inline void cryptomatte_add(const CryptomattePixel& pixel, float id, float weight) {
  for (int r = 0; r < pixel.ranks; ++r) {
    float* slot = pixel.rank(r);
    if (slot[0] == id) {
      slot[1] += weight;
      return;
    }
    if (slot[0] == 0.0f) {
      slot[0] = id;
      slot[1] = weight;
      return;
    }
  }
}

// Sorts the ranks by coverage, highest first (stable: equal weights keep their order of arrival).
void cryptomatte_sort(const CryptomattePixel& pixel);

}  // namespace morpho
