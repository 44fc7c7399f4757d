#include "shading/tiled_texture.h"

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <OpenImageIO/imageio.h>
#include <unistd.h>

#include <atomic>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <system_error>

namespace morpho {
namespace {

namespace fs = std::filesystem;

// Bumped when the copies change (filter, tiles, format), so old ones are not reused.
constexpr const char* kCopyVersion = "morpho-tx-1";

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

}  // namespace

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
    result.path = copy.string();
    result.converted = true;
    return result;
  }

  fs::create_directories(dir, ec);
  static std::atomic<unsigned> counter{0};
  const fs::path partial = fs::path(copy.string() + ".part-" + std::to_string(::getpid()) + "-" + std::to_string(counter++));
  OIIO::ImageBuf image(source, 0, 0, nullptr, &config);
  bool ok = image.read(0, 0, true);
  if (ok) {
    OIIO::ImageSpec tx;
    tx.tile_width = tx.tile_height = 64;
    tx.attribute("maketx:filtername", "box");   // the box filter of OIIO's own automip
    tx.attribute("maketx:fixnan", "black");     // Cycles zeroes non-finite texels
    tx.attribute("maketx:fileformatname", "tiff");
    tx.attribute("maketx:compute_average", 0);
    ok = OIIO::ImageBufAlgo::make_texture(OIIO::ImageBufAlgo::MakeTxTexture, image, partial.string(), tx);
  }
  if (ok) {
    fs::rename(partial, copy, ec);
    ok = !ec || fs::exists(copy);  // another render may have put its copy there first
  }
  if (!ok) {
    std::string error = image.has_error() ? image.geterror() : OIIO::geterror();
    if (error.empty()) error = ec ? ec.message() : "unknown error";
    result.problem = "no tiled copy of '" + source + "' could be made in '" + dir + "' (" + error.substr(0, error.find('\n')) +
                     "); it is read as it is, slower and with more memory";
    fs::remove(partial, ec);
    return result;
  }
  result.path = copy.string();
  result.converted = true;
  return result;
}

}  // namespace morpho
