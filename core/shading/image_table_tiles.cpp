#include "shading/image_table_tiles.h"

#include <algorithm>
#include <cmath>

#include "shading/resident_lookup.h"
#include "shading/tile_cache.h"

namespace morpho {
namespace {

namespace oiio = OIIO;

// What OIIO holds per open file beside its tiles, and the freed tile memory that malloc keeps
// while the cache evicts, as a share of the cache (measured; split_texture_budget).
constexpr double kFileStateBytes = 64.0 * 1024.0;
// ... and what the file read tile by tile holds open (the table's own ImageInput: libtiff's
// directory with a level's tile offsets and byte counts, 16 bytes a tile, and the reader's state).
constexpr double kLevelInputBytes = 64.0 * 1024.0;
constexpr double kLevelInputBytesPerTile = 16.0;
constexpr double kEvictionChurn = 0.25;

// The texels of a level read tile by tile through the TileCache: texel (x, y) lies in tile
// (x >> shift, y >> shift) of 2^shift square tiles, at (y & mask, x & mask) inside it. A read
// pins the tiles it touches (at most 4: a bicubic read spans 4 texels, a tile at least 8) until
// the accessor goes; `failed` when one could not be had (the lookup then goes through OIIO).
template <class T>
struct TileTexels {
  using Value = T;
  static constexpr bool kContiguous = false;  // a read's texels may lie in up to 4 tiles
  const TileCache& cache;
  int level = 0;
  int shift = 0, tiles_x = 0;
  struct Pin {
    int tile;
    int32_t slot;
    const T* texels;
  };
  Pin pins[4];
  int count = 0;
  bool failed = false;
  TileTexels(const TileCache& c, int l, int s, int tx) : cache(c), level(l), shift(s), tiles_x(tx) {}
  TileTexels(const TileTexels&) = delete;
  ~TileTexels() { release(); }
  void release() {
    for (int i = 0; i < count; ++i) cache.unpin(pins[i].slot);
    count = 0;
  }
  template <int kChannels>
  const T* texel(int x, int y) {
    static const T zeros[4] = {};
    const int tile = (y >> shift) * tiles_x + (x >> shift);
    const T* texels = nullptr;
    for (int i = 0; i < count; ++i) {
      if (pins[i].tile == tile) texels = pins[i].texels;
    }
    if (texels == nullptr) {
      int32_t slot = -1;
      texels = count < 4 ? static_cast<const T*>(cache.pin(level, tile, slot)) : nullptr;
      if (texels == nullptr) {
        failed = true;
        return zeros;
      }
      pins[count++] = {tile, slot, texels};
    }
    const int mask = (1 << shift) - 1;
    return texels + ((size_t(y & mask) << shift) + size_t(x & mask)) * size_t(kChannels);
  }
  template <int kChannels>
  const T* texel_if(bool in, int x, int y) {
    static const T zeros[4] = {};
    return in ? texel<kChannels>(x, y) : zeros;
  }
};

template <class T>
bool read_tiles_of(const TileCache& cache, int cache_level, int shift, int width, int height, int channels, float s, float t,
                   const TextureLookup& at, float out[4]) {
  using namespace resident_lookup;
  TileTexels<T> src(cache, cache_level, shift, (width + (1 << shift) - 1) >> shift);
  switch (channels) {
    case 1: read_level_with<1>(src, width, height, s, t, at, out); break;
    case 2: read_level_with<2>(src, width, height, s, t, at, out); break;
    case 3: read_level_with<3>(src, width, height, s, t, at, out); break;
    default: read_level_with<4>(src, width, height, s, t, at, out); break;
  }
  return !src.failed;
}

}  // namespace

bool read_tiled_level(const TileCache& cache, const TiledLevels& tiled, int level, bool u8, int width, int height,
                      int channels, float s, float t, const TextureLookup& at, float out[4]) {
  const int cache_level = tiled.cache_levels[size_t(level)];
  return u8 ? read_tiles_of<uint8_t>(cache, cache_level, tiled.shift, width, height, channels, s, t, at, out)
            : read_tiles_of<float>(cache, cache_level, tiled.shift, width, height, channels, s, t, at, out);
}

int make_tiled_levels(TileCache& cache, const std::string& file, bool unassociated, int channels, bool u8,
                      const std::vector<ImageLevel>& levels, int end, TiledLevels& tiled) {
  // The levels as OIIO's cache reads them: the same file, opened with the same alpha setting, its
  // tiles converted as the resident levels are (8-bit as bytes, the rest as float).
  tiled.count = 0;
  tiled.cache_levels.clear();
  tiled.input.reset();
  oiio::ImageSpec config;
  if (unassociated) config.attribute("oiio:UnassociatedAlpha", 1);
  auto in = oiio::ImageInput::open(file, &config);
  if (!in) {
    (void)oiio::geterror();
    return 0;
  }
  const oiio::TypeDesc format = u8 ? oiio::TypeDesc::UINT8 : oiio::TypeDesc::FLOAT;
  int shift = -1, count = 0;
  for (int m = 0; m < end; ++m, ++count) {
    const ImageLevel& level = levels[size_t(m)];
    if (!in->seek_subimage(0, m)) break;
    const oiio::ImageSpec& spec = in->spec();
    const int tile = spec.tile_width;
    // Square tiles of a power of two, at least 8 wide (a bicubic read's 4 x 4 texels in 4 tiles
    // at most), the same in every level, the level as OIIO has it, 8-bit where it is held so.
    int s = 0;
    while (s < 16 && (1 << s) < tile) ++s;
    if (tile < 8 || (1 << s) != tile || spec.tile_height != tile || spec.tile_depth > 1 || spec.width != level.width ||
        spec.height != level.height || spec.x != 0 || spec.y != 0 || spec.nchannels < channels ||
        (u8 != (spec.format == oiio::TypeDesc::UINT8)) || (shift >= 0 && s != shift)) {
      break;
    }
    shift = s;
  }
  (void)in->geterror();
  if (count == 0) return 0;
  tiled.shift = shift;
  tiled.input = std::move(in);
  oiio::ImageInput* input = tiled.input.get();
  const int tile = 1 << shift;
  const size_t tile_bytes = size_t(tile) * size_t(tile) * size_t(channels) * format.size();
  for (int m = 0; m < count; ++m) {
    const int width = levels[size_t(m)].width, height = levels[size_t(m)].height;
    const int tiles_x = (width + tile - 1) / tile, tiles_y = (height + tile - 1) / tile;
    // Tiles stored as they are held (all channels, 8-bit or float) are read straight into the
    // slot (read_native_tile: for an uncompressed copy one read of the tile's bytes); others
    // through read_tiles, which converts (half to float) through a buffer of its own.
    oiio::ImageSpec level_spec;
    const bool native = input->seek_subimage(0, m, level_spec) && level_spec.nchannels == channels && level_spec.format == format;
    tiled.cache_levels.push_back(cache.add_level(tiles_x * tiles_y, tile_bytes, [=](int index, void* texels) {
      const int x0 = (index % tiles_x) * tile, y0 = (index / tiles_x) * tile;
      if (native) {
        const bool ok = input->read_native_tile(0, m, x0, y0, 0, texels);
        if (!ok) (void)input->geterror();
        return ok;
      }
      const oiio::stride_t xstride = oiio::stride_t(format.size()) * channels, ystride = xstride * tile;
      const bool ok = input->read_tiles(0, m, x0, std::min(x0 + tile, width), y0, std::min(y0 + tile, height), 0, 1, 0,
                                        channels, format, texels, xstride, ystride, oiio::AutoStride);
      if (!ok) (void)input->geterror();
      return ok;
    }));
  }
  tiled.count = count;
  return count;
}

double tiled_reader_bytes(const TiledLevels& tiled, int width, int height) {
  if (tiled.input == nullptr) return 0.0;
  // The finest level's directory at most (the reader holds one level's at a time).
  const int tile = 1 << tiled.shift;
  const double tiles = std::ceil(double(width) / tile) * std::ceil(double(height) / tile);
  return kLevelInputBytes + kLevelInputBytesPerTile * tiles;
}

TextureBudget split_texture_budget(float max_memory_mb, const TextureHoldings& held) {
  // The limit bounds what the textures add to the process, not only OIIO's tiles: the resident
  // levels, OIIO's state per open file (ImageSpecs per MIP level, decompressor states, tile map:
  // 0.9 MiB for 16 files, heaptrack) and, while the cache evicts, the freed tiles that malloc keeps
  // in the render threads' arenas (1.7-2.1 MiB at an 8 MiB cache: 20-25 %; bench/textures_memory.py,
  // docs/PERFORMANCE.md). OIIO's cache gets what is left of them.
  //
  // The table's own tile cache (levels read tile by tile) takes a share of what is left as its
  // levels' share of the bytes not held whole (OIIO serves the rest), without the churn: its
  // buffers are reused in place, never freed while it holds them. Each file it reads is open once
  // more (kLevelInputBytes, kLevelInputBytesPerTile).
  const double mib = 1024.0 * 1024.0;
  const double rest = double(max_memory_mb) - double(held.resident_bytes) / mib -
                      (double(held.files) * kFileStateBytes + held.reader_bytes) / mib;
  const int64_t not_held = held.tiled_bytes + held.oiio_bytes;
  const double tiled_share = not_held > 0 ? double(held.tiled_bytes) / double(not_held) : 0.0;
  const double tile_mb = std::max(rest, 0.0) * tiled_share;
  const double oiio_share = 1.0 - tiled_share;
  const double mb =
      std::max(std::max(rest, 0.0) * oiio_share / (1.0 + kEvictionChurn), 0.25 * double(max_memory_mb) * oiio_share);
  TextureBudget budget;
  budget.oiio_mb = float(std::max(mb, 0.25));
  budget.tile_bytes = int64_t(tile_mb * mib);
  return budget;
}

}  // namespace morpho
