// Tiled, MIP-mapped copies of large scanline images (PNG, JPEG, scanline TIFF/EXR), as maketx
// makes them. OpenImageIO's cache reads a scanline file through autotile and automip: each tile
// row it misses is decoded from the file's start when it lies above the last one read (PNG and
// JPEG cannot seek), and each MIP level is resampled through the cache from the level below,
// so a 4096^2 PNG on a receding floor is decoded again and again and its levels are held while
// they are made (measured: 16 such images under a 64 MB cache, > 200 MB of RSS growth and more
// than 10 minutes for a 2-sample 480 x 240 frame; bench/textures_memory.py). Reading a tiled,
// MIP-mapped copy instead, the cache loads only the 64^2 tiles a lookup touches, at the level
// the ray footprint asks for, and its max_memory_MB bounds what is held.
//
// The copy is made once per file version (path, size, modification time, alpha association)
// into a cache folder and reused by later renders; renders that make it at once each write a
// file of their own and rename it into place.
#pragma once

#include <OpenImageIO/imagecache.h>

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace morpho {

// The folder of the copies: $MORPHO_TEXTURE_CACHE_DIR, else $XDG_CACHE_HOME/morpho/textures,
// else ~/.cache/morpho/textures. MORPHO_TEXTURE_CACHE_DIR=off turns the copies off.
std::string tiled_texture_cache_dir();

// The copies' disk budget: $MORPHO_TEXTURE_CACHE_MB megabytes, else kTiledCopyDefaultLimitMB.
// Copies are uncompressed (a 4096^2 RGB 8-bit image takes 68 MB), each file version and each
// new copy version (kCopyVersion) makes another, and nothing else ever removes them.
constexpr unsigned long long kTiledCopyDefaultLimitMB = 8192;
uint64_t tiled_texture_cache_limit_bytes();
// A copy used within this time is never pruned: a render in progress may reopen it.
constexpr std::chrono::seconds kTiledCopyKeepRecent{3600};

struct PrunedCopies {
  std::vector<std::string> removed;
  uint64_t bytes_left = 0;  // the copies' total size after pruning
};
// Removes the least recently used copies (*.tx in `dir`, by modification time, which a reuse
// renews) until their total size is at most `limit_bytes`, but none used within `keep_recent`;
// and partial copies (*.tx.part-*) older than a day, left by a process killed while writing.
// Other files are left alone. Runs after each new copy is written.
PrunedCopies prune_tiled_texture_cache(const std::string& dir, uint64_t limit_bytes, std::chrono::seconds keep_recent);

// Images up to this many pixels are read as they are (a few tile rows; the copy would cost more).
constexpr long long kTiledCopyMinPixels = 1024LL * 1024LL;

struct TiledTexture {
  std::string path;     // what to read: the copy, or `source` itself when it needs none
  std::string problem;  // why no copy could be made (then `path` is the source), else empty
  bool converted = false;
};

// The file to read for `source`: itself when it is already tiled and MIP-mapped, small or the
// copies are off; else the copy, made now if missing. `associate` says whether colour is read
// premultiplied (OIIO's default) or straight (oiio:UnassociatedAlpha), as the cache will read it.
TiledTexture tiled_texture_for(const std::string& source, bool associate);

// The same for an image held in memory (packed and generated images): `cache_name` is read
// through `cache` (its values as the image table serves them: associated or not, NaN zeroed) and
// written as a tiled, MIP-mapped copy named by `content_key` (the pixels' own hash and layout).
// OIIO's automip of an untiled memory image resamples each level through the cache at every
// miss, as for files. Images up to kTiledCopyMinPixels stay in memory (path empty).
TiledTexture tiled_texture_for_pixels(OIIO::ImageCache* cache, const std::string& cache_name, const std::string& label,
                                      const std::string& content_key, long long pixel_count);

// A 64-bit FNV-1a hash of bytes (names the copies; the same in every process and build).
uint64_t content_hash(const void* data, size_t bytes, uint64_t seed = 1469598103934665603ull);

}  // namespace morpho
