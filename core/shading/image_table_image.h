// What image_table.cpp and image_table_kinds.cpp share (the OIIO plugin's, not a public header):
// an ImageTable's image, and the steps of its general lookup that a kind lookup takes too
// (lookup_tile for coordinates the held reads cannot index, read_probes for a level not held),
// inline in both.
#pragma once

#include <OpenImageIO/texture.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "shading/held_image.h"
#include "shading/image_lookup_finish.h"
#include "shading/image_table.h"
#include "shading/image_table_tiles.h"
#include "shading/resident_lookup.h"
#include "shading/tile_cache.h"

namespace morpho {

namespace image_table_detail {
inline constexpr float kMissing[4] = {1.0f, 0.0f, 1.0f, 1.0f};  // Cycles' TEX_IMAGE_MISSING_R/G/B/A
}  // namespace image_table_detail

struct ImageTable::Image {
  std::string key;
  std::string what;  // "image '<name>'", for warnings
  bool finiteness_checked = false;  // scanned for NaN/Inf once (add: pixel arrays; make_resident: files)
  ImageColorSpace colorspace = ImageColorSpace::Srgb;
  ImageAlpha alpha = ImageAlpha::Straight;
  bool associated = true;  // premultiplied when read: the Alpha output may unassociate it
  std::vector<int> tiles;  // UDIM tile numbers, parallel to handles; empty: one image
  std::vector<OIIO::TextureSystem::TextureHandle*> handles;  // null: that tile is missing
  std::vector<int> channels;
  // MIP levels as OIIO has them (non-UDIM images with a plain data window): their sizes, for
  // OIIO's level choice (oiio_probes), and the coarsest of them held in memory when the limit
  // allows (update_residency): a lookup that OIIO would make as one probe of a held level reads
  // it directly instead of going through OIIO's cache.
  using Level = ImageLevel;
  std::vector<Level> levels;  // every level; texels only in those from first_resident on
  bool levels_u8 = false;
  std::vector<int64_t> pyramid_bytes;  // pyramid_bytes[m]: levels m, m + 1, ... together, as held
  std::string file;  // the file OIIO reads (empty: pixels in memory), and how it reads its alpha
  bool file_unassociated = false;
  int first_resident = -1;  // -1: none held
  int64_t file_bytes = 0;  // its texels at every level in every UDIM tile, about (OIIO's share of the limit)
  // Levels [0, tiled.count) read tile by tile through the table's TileCache (levels of a tiled,
  // MIP-mapped file, its tiled copy, that are not held whole; shading/image_table_tiles.h).
  TiledLevels tiled;
  // Its lookups by interpolation and extension when its levels are held and its kind has a
  // specialised one (ImageTable::choose_kind_lookups), else null: the general path.
  KindLookup kind[3][3] = {};
  bool resident() const { return first_resident >= 0; }
  bool direct() const { return first_resident >= 0 || tiled.count > 0; }
  bool missing() const {
    return std::all_of(handles.begin(), handles.end(), [](auto* h) { return h == nullptr; });
  }
};

// read_resident and lookup_tile are inlined into their callers (lookup_general, and a kind lookup's
// coordinates it cannot index): a lookup is then one call from the core (with the reads of the
// level it picks), not three with their frames (callgrind).
[[gnu::always_inline]] inline bool ImageTable::read_resident(const Image& image, float s, float t, const TextureLookup& at,
                                                             float rnd, float texel[4]) const {
  using namespace resident_lookup;
  // Texel indices stay well inside int (levels up to 16k wide, probes within 1000 of (s, t)).
  if (!(std::isfinite(s) && std::isfinite(t)) || std::abs(s) > 1e5f || std::abs(t) > 1e5f) return false;
  OiioProbes probes;
  oiio_probes_of(image.levels, at, rnd, probes);
  return read_probes(image, probes, s, t, at, texel);
}

template <class Probes>
[[gnu::always_inline]] inline bool ImageTable::read_probes(const Image& image, const Probes& probes, float s, float t,
                                                           const TextureLookup& at, float texel[4]) const {
  using namespace resident_lookup;
  const int channels = image.channels[0];
  const Image::Level& l = image.levels[size_t(probes.level)];
  if (!image.resident() || probes.level < image.first_resident) {
    if (probes.level >= image.tiled.count) return false;  // a level OIIO's cache holds
    // A level read tile by tile (the same reads, the texels from the tile cache).
    const int level = probes.level;  // captured alone: the probes' type is the plugin's own (hidden)
    return add_probes(probes, s, t, channels, [&](float si, float ti, float value[4]) {
      return read_tiled_level(*tiles_, image.tiled, level, image.levels_u8, l.width, l.height, channels, si, ti, at, value);
    }, texel);
  }
  return add_probes(probes, s, t, channels, [&](float si, float ti, float value[4]) {
    read_held_level(l.texels_u8.data(), l.texels_f32.data(), image.levels_u8, l.width, l.height, channels, si, ti, at, value);
    return true;
  }, texel);
}

[[gnu::always_inline]] inline void ImageTable::lookup_tile(const Image& image, size_t tile, float s, float t, const TextureLookup& at,
                                                            float rgba[4]) const {
  OIIO::TextureSystem::TextureHandle* handle = image.handles[tile];
  if (handle == nullptr) {
    std::copy_n(image_table_detail::kMissing, 4, rgba);
    return;
  }
  const int channels = image.channels[tile];
  float texel[4] = {0, 0, 0, 0};
  const float rnd = image_lookup::stochastic_mip_choice(s, t);
  if (!(image.direct() && read_resident(image, s, t, at, rnd, texel))) [[unlikely]] {
    if (!lookup_oiio(image, tile, s, t, at, rnd, texel)) {
      std::copy_n(image_table_detail::kMissing, 4, rgba);
      return;
    }
  }
  image_lookup::rgba_from_texel(texel, {channels, image.colorspace, image.alpha, image.associated}, s, t, at, rgba);
}

}  // namespace morpho
