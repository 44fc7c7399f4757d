#include "render/cryptomatte.h"

#include <algorithm>
#include <cstdio>
#include <cstring>

namespace morpho {
namespace {

uint32_t rotl32(uint32_t x, int r) { return (x << r) | (x >> (32 - r)); }

std::string hex8(uint32_t value) {
  char text[9];
  std::snprintf(text, sizeof(text), "%08x", value);
  return text;
}

void append_json_string(std::string& out, std::string_view s) {
  out += '"';
  for (const char c : s) {
    const unsigned char u = static_cast<unsigned char>(c);
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (u < 0x20) {
      char escaped[7];
      std::snprintf(escaped, sizeof(escaped), "\\u%04x", u);
      out += escaped;
    } else {
      out += c;  // UTF-8 passes through unchanged
    }
  }
  out += '"';
}

}  // namespace

// MurmurHash3_x86_32 (Austin Appleby, public domain): 4-byte little-endian blocks, tail, fmix32.
uint32_t murmur_hash3_32(std::string_view data, uint32_t seed) {
  constexpr uint32_t c1 = 0xcc9e2d51u, c2 = 0x1b873593u;
  const size_t blocks = data.size() / 4;
  const auto* bytes = reinterpret_cast<const unsigned char*>(data.data());
  uint32_t h = seed;
  for (size_t i = 0; i < blocks; ++i) {
    uint32_t k = uint32_t(bytes[4 * i]) | uint32_t(bytes[4 * i + 1]) << 8 | uint32_t(bytes[4 * i + 2]) << 16 |
                 uint32_t(bytes[4 * i + 3]) << 24;
    k *= c1;
    k = rotl32(k, 15);
    k *= c2;
    h ^= k;
    h = rotl32(h, 13);
    h = h * 5 + 0xe6546b64u;
  }
  const unsigned char* tail = bytes + 4 * blocks;
  uint32_t k = 0;
  switch (data.size() & 3) {
    case 3: k ^= uint32_t(tail[2]) << 16; [[fallthrough]];
    case 2: k ^= uint32_t(tail[1]) << 8; [[fallthrough]];
    case 1:
      k ^= tail[0];
      k *= c1;
      k = rotl32(k, 15);
      k *= c2;
      h ^= k;
  }
  h ^= uint32_t(data.size());
  h ^= h >> 16;
  h *= 0x85ebca6bu;
  h ^= h >> 13;
  h *= 0xc2b2ae35u;
  h ^= h >> 16;
  return h;
}

float cryptomatte_float_from_hash(uint32_t hash) {
  const uint32_t mantissa = hash & ((1u << 23) - 1u);
  const uint32_t exponent = std::clamp((hash >> 23) & 0xffu, 1u, 254u);
  const uint32_t bits = (hash & 0x80000000u) | (exponent << 23) | mantissa;
  float f;
  std::memcpy(&f, &bits, sizeof(f));
  return f;
}

std::string cryptomatte_manifest(std::vector<std::string> names) {
  std::sort(names.begin(), names.end());
  names.erase(std::unique(names.begin(), names.end()), names.end());
  std::string out = "{";
  for (const std::string& name : names) {
    if (out.size() > 1) out += ',';
    append_json_string(out, name);
    out += ':';
    append_json_string(out, hex8(murmur_hash3_32(name)));
  }
  return out + "}";
}

std::string cryptomatte_metadata_prefix(std::string_view layer_name) {
  return "cryptomatte/" + hex8(murmur_hash3_32(layer_name)).substr(0, 7) + "/";
}

void cryptomatte_sort(const CryptomattePixel& pixel) {
  // Insertion sort: a handful of ranks per pixel.
  for (int i = 1; i < pixel.ranks && pixel.rank(i)[0] != 0.0f; ++i) {
    for (int j = i; j > 0 && pixel.rank(j)[1] > pixel.rank(j - 1)[1]; --j) {
      std::swap(pixel.rank(j)[0], pixel.rank(j - 1)[0]);
      std::swap(pixel.rank(j)[1], pixel.rank(j - 1)[1]);
    }
  }
}

}  // namespace morpho
