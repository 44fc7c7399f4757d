#include "shading/tiled_texture.h"

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <OpenImageIO/imageio.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cctype>
#include <cstring>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <system_error>
#include <vector>

namespace morpho {
namespace {

namespace fs = std::filesystem;

// Bumped when the copies change (filter, tiles, format, compression), so old ones are not reused.
constexpr const char* kCopyVersion = "morpho-tx-2";

// FNV-1a, 64 bits: a name for the copy that is the same in every process and build.
uint64_t fnv1a(const std::string& text) {
  uint64_t h = 1469598103934665603ull;
  for (const unsigned char c : text) h = (h ^ c) * 1099511628211ull;
  return h;
}

std::string hex(uint64_t v) {
  char buf[17];
  std::snprintf(buf, sizeof(buf), "%016llx", static_cast<unsigned long long>(v));
  return buf;
}

OIIO::ImageSpec read_config(bool associate) {
  OIIO::ImageSpec config;
  if (!associate) config.attribute("oiio:UnassociatedAlpha", 1);
  return config;
}

// Writes `image` as a tiled, MIP-mapped TIFF at `copy` (through a file of this process's own,
// renamed into place). Returns the error, or empty.
std::string write_tiled_copy(const OIIO::ImageBuf& image, const fs::path& copy) {
  std::error_code ec;
  fs::create_directories(copy.parent_path(), ec);
  static std::atomic<unsigned> counter{0};
  const fs::path partial = fs::path(copy.string() + ".part-" + std::to_string(::getpid()) + "-" + std::to_string(counter++));
  OIIO::ImageSpec tx;
  tx.tile_width = tx.tile_height = 64;
  tx.attribute("maketx:filtername", "box");  // the box filter of OIIO's own automip
  tx.attribute("maketx:fixnan", "black");    // Cycles zeroes non-finite texels
  tx.attribute("maketx:fileformatname", "tiff");
  tx.attribute("maketx:compute_average", 0);
  // Uncompressed (OIIO's default is zip): every render reads the tiles its lookups touch and the
  // resident coarse levels (image_table.cpp) afresh, and inflating them was most of that (the
  // textured room at 32 spp: texture cost -17 %, bench/textures_speed_render.py A/B, docs/PERFORMANCE.md)
  // for 1.75 x the disk (a 4096^2 RGB 8-bit copy 38 -> 68 MB; photos compress no better than noise).
  tx.attribute("compression", "none");
  bool ok = OIIO::ImageBufAlgo::make_texture(OIIO::ImageBufAlgo::MakeTxTexture, image, partial.string(), tx);
  std::string error;
  if (ok) {
    fs::rename(partial, copy, ec);
    if (ec && !fs::exists(copy)) error = ec.message();  // another render may have put its copy there first
  } else {
    error = OIIO::geterror();
    if (error.empty()) error = "unknown error";
  }
  if (!error.empty()) fs::remove(partial, ec);
  return error.substr(0, error.find('\n'));
}

// A reused copy's modification time is renewed: the cache's pruning removes the least recently
// used copies first, and the mtime is what it sorts by (atime is not kept on most mounts).
void mark_used(const fs::path& copy) {
  std::error_code ec;
  fs::last_write_time(copy, fs::file_time_type::clock::now(), ec);
}

// After a new copy: keep the folder within its budget.
void prune_after_write(const std::string& dir) {
  prune_tiled_texture_cache(dir, tiled_texture_cache_limit_bytes(), kTiledCopyKeepRecent);
}

}  // namespace

uint64_t content_hash(const void* data, size_t bytes, uint64_t seed) {
  // FNV-1a over 8-byte words (then the tail bytes): fast enough for 64 MB images.
  uint64_t h = seed;
  const auto* p = static_cast<const unsigned char*>(data);
  size_t i = 0;
  for (; i + 8 <= bytes; i += 8) {
    uint64_t w;
    std::memcpy(&w, p + i, 8);
    h = (h ^ w) * 1099511628211ull;
  }
  for (; i < bytes; ++i) h = (h ^ p[i]) * 1099511628211ull;
  return h;
}

TiledTexture tiled_texture_for_pixels(OIIO::ImageCache* cache, const std::string& cache_name, const std::string& label,
                                      const std::string& content_key, long long pixel_count) {
  TiledTexture result;
  const std::string dir = tiled_texture_cache_dir();
  if (dir.empty() || pixel_count <= kTiledCopyMinPixels) return result;
  std::string stem;
  for (const char c : label) stem += std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
  const fs::path copy = fs::path(dir) / ("pixels-" + stem.substr(0, 40) + "-" + hex(fnv1a(std::string(kCopyVersion) + "|" + content_key)) + ".tx");
  std::error_code ec;
  if (fs::exists(copy, ec)) {
    mark_used(copy);
  } else {
    // The pixels as the cache serves them (through the image table's memory ImageInput).
    const OIIO::ustring name(cache_name);
    OIIO::ImageSpec spec;
    std::string error;
    if (cache->get_imagespec(name, spec, 0, 0)) {
      spec.tile_width = spec.tile_height = spec.tile_depth = 0;  // the cache's autotile is not the image's
      OIIO::ImageBuf image(spec);
      if (cache->get_pixels(name, 0, 0, 0, spec.width, 0, spec.height, 0, 1, spec.format, image.localpixels())) {
        error = write_tiled_copy(image, copy);
      } else {
        error = cache->geterror();
      }
    } else {
      error = cache->geterror();
    }
    if (error.empty() && !fs::exists(copy, ec)) error = "no copy was written";
    cache->invalidate(OIIO::ustring(cache_name));  // its tiles were only needed for the copy
    if (!error.empty()) {
      result.problem = "no tiled copy of its pixels could be made in '" + dir + "' (" + error.substr(0, error.find('\n')) +
                       "); they are read from memory, slower";
      return result;
    }
    prune_after_write(dir);
  }
  result.path = copy.string();
  result.converted = true;
  return result;
}

std::string tiled_texture_cache_dir() {
  if (const char* dir = std::getenv("MORPHO_TEXTURE_CACHE_DIR"); dir != nullptr && *dir != '\0') {
    return std::string(dir) == "off" ? std::string() : std::string(dir);
  }
  if (const char* xdg = std::getenv("XDG_CACHE_HOME"); xdg != nullptr && *xdg != '\0') {
    return (fs::path(xdg) / "morpho" / "textures").string();
  }
  if (const char* home = std::getenv("HOME"); home != nullptr && *home != '\0') {
    return (fs::path(home) / ".cache" / "morpho" / "textures").string();
  }
  return {};
}

TiledTexture tiled_texture_for(const std::string& source, bool associate) {
  TiledTexture result;
  result.path = source;
  const std::string dir = tiled_texture_cache_dir();
  if (dir.empty() || source.empty()) return result;

  const OIIO::ImageSpec config = read_config(associate);
  {
    auto input = OIIO::ImageInput::open(source, &config);
    if (!input) {
      (void)OIIO::geterror();
      return result;  // the image table reports what OIIO says when it opens the file itself
    }
    const OIIO::ImageSpec& spec = input->spec();
    const bool tiled = spec.tile_width > 0 && spec.tile_height > 0;
    OIIO::ImageSpec level1;
    const bool mipmapped = input->seek_subimage(0, 1, level1);
    if ((tiled && mipmapped) || (long long)spec.width * (long long)spec.height <= kTiledCopyMinPixels) return result;
  }

  std::error_code ec;
  const fs::path from = fs::absolute(fs::path(source), ec);
  const auto size = fs::file_size(from, ec);
  if (ec) return result;
  const auto mtime = fs::last_write_time(from, ec).time_since_epoch().count();
  if (ec) return result;
  const std::string key = std::string(kCopyVersion) + "|" + from.string() + "|" + std::to_string(size) + "|" +
                          std::to_string(mtime) + "|" + (associate ? "associated" : "straight");
  const fs::path copy = fs::path(dir) / (from.stem().string() + "-" + hex(fnv1a(key)) + ".tx");
  if (fs::exists(copy, ec)) {
    mark_used(copy);
    result.path = copy.string();
    result.converted = true;
    return result;
  }

  OIIO::ImageBuf image(source, 0, 0, nullptr, &config);
  std::string error;
  if (!image.read(0, 0, true)) error = image.geterror();
  if (error.empty()) error = write_tiled_copy(image, copy);
  if (!error.empty()) {
    result.problem = "no tiled copy of '" + source + "' could be made in '" + dir + "' (" + error.substr(0, error.find('\n')) +
                     "); it is read as it is, slower and with more memory";
    return result;
  }
  prune_after_write(dir);
  result.path = copy.string();
  result.converted = true;
  return result;
}

uint64_t tiled_texture_cache_limit_bytes() {
  if (const char* mb = std::getenv("MORPHO_TEXTURE_CACHE_MB"); mb != nullptr && *mb != '\0') {
    char* end = nullptr;
    const double value = std::strtod(mb, &end);
    if (end != mb && *end == '\0' && value >= 0.0 && value < 1e12) return uint64_t(value * 1024.0 * 1024.0);
  }
  return kTiledCopyDefaultLimitMB * 1024ull * 1024ull;
}

PrunedCopies prune_tiled_texture_cache(const std::string& dir, uint64_t limit_bytes, std::chrono::seconds keep_recent) {
  PrunedCopies result;
  struct Copy {
    fs::path path;
    fs::file_time_type used;
    uint64_t bytes;
  };
  std::vector<Copy> copies;
  std::error_code ec;
  const auto now = fs::file_time_type::clock::now();
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    std::error_code entry_ec;
    if (!it->is_regular_file(entry_ec)) continue;
    const fs::path& path = it->path();
    const auto used = fs::last_write_time(path, entry_ec);
    if (entry_ec) continue;
    const std::string name = path.filename().string();
    if (name.find(".tx.part-") != std::string::npos) {
      // A partial copy of a process that was killed while writing it (a live writer renames it
      // within minutes).
      if (now - used > std::chrono::hours(24) && fs::remove(path, entry_ec)) result.removed.push_back(path.string());
      continue;
    }
    if (path.extension() != ".tx") continue;  // only what this cache writes
    const auto bytes = fs::file_size(path, entry_ec);
    if (!entry_ec) copies.push_back({path, used, uint64_t(bytes)});
  }
  uint64_t total = 0;
  for (const Copy& c : copies) total += c.bytes;
  std::sort(copies.begin(), copies.end(), [](const Copy& a, const Copy& b) { return a.used < b.used; });
  for (const Copy& c : copies) {
    if (total <= limit_bytes) break;
    // A copy used recently may be open in a render (OIIO's cache can close and reopen its files).
    if (now - c.used < keep_recent) break;  // sorted by use: every later copy is more recent
    std::error_code remove_ec;
    if (fs::remove(c.path, remove_ec)) {
      total -= c.bytes;
      result.removed.push_back(c.path.string());
    }
  }
  result.bytes_left = total;
  return result;
}

}  // namespace morpho
