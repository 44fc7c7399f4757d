// The image table's (shading/image_table.h) MIP levels that are not held whole, read tile by tile
// through its TileCache (shading/tile_cache.h) from the tiled copy (shading/tiled_texture.h) on
// first touch, with the resident levels' own arithmetic (shading/resident_lookup.h); and how the
// texture memory limit is split between what the table holds whole, its tile cache and OIIO's.
// Internal to the OIIO plugin (libmorpho_oiio.so): only image_table*.cpp include it.
#pragma once

#include <OpenImageIO/imageio.h>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "shading/image_table.h"

namespace morpho {

class TileCache;

// One MIP level of an image as OIIO has it: its size, and its texels while held whole (8-bit
// files as stored, a quarter of the memory; the rest as float).
struct ImageLevel {
  int width = 0, height = 0;
  std::vector<float> texels_f32;
  std::vector<uint8_t> texels_u8;
};

// An image's levels [0, count) read tile by tile: their numbers in the tile cache, the tile size
// (2^shift square) and the file they are read from, open once (a reader per level held 5 levels x
// 16 images open under bench/textures_memory.py's 8 MiB limit, 1.15 x the limit; switching levels
// re-reads a TIFF directory, not measurable beside the tile reads).
struct TiledLevels {
  int count = 0;
  int plan = -1;  // the levels asked for (ImageTable::update_residency): remade when it changes
  int shift = 0;
  std::vector<int> cache_levels;
  std::unique_ptr<OIIO::ImageInput> input;
};

// Registers with `cache` the levels [0, end) of `file` as OIIO's cache reads them (opened with
// the same alpha setting, `channels` channels, 8-bit as bytes when `u8`, else float), or as many
// of them from level 0 on as have square power-of-two tiles at least 8 wide of one size and
// `levels`' sizes; fills `tiled` and returns that count (0: none, the lookups go through OIIO).
int make_tiled_levels(TileCache& cache, const std::string& file, bool unassociated, int channels, bool u8,
                      const std::vector<ImageLevel>& levels, int end, TiledLevels& tiled);

// One probe of level `level` (width x height, `channels` channels) at (s, t) read from its tiles,
// as resident_lookup::read_level reads a level held whole; false when a tile could not be had.
bool read_tiled_level(const TileCache& cache, const TiledLevels& tiled, int level, bool u8, int width, int height,
                      int channels, float s, float t, const TextureLookup& at, float out[4]);

// What the texture memory limit has to cover besides OIIO's tiles, summed over the images.
struct TextureHoldings {
  int64_t files = 0;           // files open in OIIO's cache
  double reader_bytes = 0.0;   // the tiled levels' open readers (tiled_reader_bytes)
  int64_t resident_bytes = 0;  // levels held whole
  int64_t tiled_bytes = 0;     // texels of the levels read tile by tile
  int64_t oiio_bytes = 0;      // texels OIIO's cache serves
};
// What one image's open tile reader holds (libtiff's directory of its finest level, width x
// height: a level's tile offsets and byte counts, 16 bytes a tile, and the reader's state).
double tiled_reader_bytes(const TiledLevels& tiled, int width, int height);

// OIIO's cache limit (MB) and the tile cache's budget (bytes) under `max_memory_mb`.
struct TextureBudget {
  float oiio_mb = 0.0f;
  int64_t tile_bytes = 0;
};
TextureBudget split_texture_budget(float max_memory_mb, const TextureHoldings& held);

}  // namespace morpho
