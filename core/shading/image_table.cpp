#include "shading/image_table.h"

#include <OpenImageIO/fmath.h>
#include <OpenImageIO/imagecache.h>
#include <OpenImageIO/imageio.h>
#include <OpenImageIO/texture.h>

#include <algorithm>
#include <cmath>
#include <cstring>

#include "shading/color_util.h"
#include "shading/held_image.h"
#include "shading/image_lookup_finish.h"
#include "shading/image_table_image.h"
#include "shading/image_table_tiles.h"
#include "shading/memory_image_input.h"
#include "shading/resident_lookup.h"
#include "shading/tile_cache.h"
#include "shading/tiled_texture.h"

namespace morpho {
namespace {

namespace oiio = OIIO;

using image_table_detail::kMissing;

// The coarsest MIP levels of each image, as many as fit in this share of the texture memory limit
// (all images together), are held in memory beside OIIO's cache (whose limit shrinks by as much):
// a lookup that OIIO would make as one probe of a held level then reads its texels directly, as
// Cycles does for every image, without the cache's tile finds (an HDR world is read once per
// escaping ray and per world light sample; a floor seen to the horizon mostly from coarse levels).
constexpr double kResidentShare = 0.25;
// ... and at most this much per image: reading levels whole costs the decoding of all their tiles
// in every render, which the lookups of a large image's finest levels (near the camera only) do not
// repay (bench/textures_speed.py: 4096^2 level 0 resident, the room's texture cost at 16 spp went
// from 1.24x to 1.66x Cycles'). Levels 1.. of a 4096^2 RGB 8-bit image are 16 MiB minus a little;
// an HDR world of 1024 x 512 float RGBA with its levels, 10.7 MiB.
constexpr int64_t kResidentMaxBytes = int64_t(16) << 20;
// ... and from no level finer than this many texels (about a 2 Mpixel frame's): a finer level is
// read by few lookups (the textured room at 480 x 270, 16 spp: 0.14 % of its 4096^2 floor's at
// level 1, 1.2 % at level 0), so OIIO's cache reads the tiles they touch instead.
constexpr int64_t kResidentMaxTexels = int64_t(1) << 21;
// ... and not less than this (unless the whole pyramid is smaller): levels of a few tiles are
// cheap through OIIO's cache too, and a tiny limit holds nothing.
constexpr int64_t kResidentMinBytes = int64_t(64) << 10;
bool is_data(ImageColorSpace cs) { return cs == ImageColorSpace::NonColor; }
// Cycles associates alpha on load unless the image is data or its alpha is Channel Packed / None.
bool associates(const ImageDesc& d) {
  return !(is_data(d.colorspace) || d.alpha == ImageAlpha::ChannelPacked || d.alpha == ImageAlpha::None);
}

std::string udim_path(const std::string& pattern, int tile) {
  std::string path = pattern;
  const size_t at = path.find("<UDIM>");
  if (at != std::string::npos) path.replace(at, 6, std::to_string(tile));
  return path;
}

oiio::TextureOpt::Wrap wrap_of(TextureExtension e) {
  switch (e) {
    case TextureExtension::Extend: return oiio::TextureOpt::WrapClamp;
    case TextureExtension::Clip: return oiio::TextureOpt::WrapBlack;
    default: return oiio::TextureOpt::WrapPeriodic;
  }
}

oiio::TextureOpt::InterpMode interp_of(TextureInterpolation i) {
  switch (i) {
    case TextureInterpolation::Closest: return oiio::TextureOpt::InterpClosest;
    case TextureInterpolation::Cubic: return oiio::TextureOpt::InterpBicubic;
    default: return oiio::TextureOpt::InterpBilinear;
  }
}

}  // namespace

// Private texture systems are recycled, never destroyed. OpenImageIO keeps each thread's state
// for a cache (its tile microcache, its file map) in a thread-specific pointer owned by that
// cache; the threads here outlive scenes (TBB's workers, Blender's). Destroying a cache and
// creating the next one, whose thread-specific pointer may reuse the dead one's address, left a
// worker thread with the old cache's per-thread state: OIIO 2.4 then released tiles of the
// destroyed cache (a crash in ImageCacheTile::~ImageCacheTile, or "decr_tiles: Assertion
// 'm_mem_used >= 0'") after a few dozen renders of a scene with an image world in one process.
// A recycled system keeps its own per-thread state; everything it cached is invalidated first.
class TextureSystemPool {
 public:
  static TextureSystemPool& get() {
    static TextureSystemPool* pool = new TextureSystemPool;  // never destroyed: threads may still use them at exit
    return *pool;
  }
  oiio::TextureSystem* take() {
    std::lock_guard<std::mutex> lock(mutex_);
    if (free_.empty()) return oiio::TextureSystem::create(false);
    oiio::TextureSystem* ts = free_.back();
    free_.pop_back();
    return ts;
  }
  void give_back(oiio::TextureSystem* ts) {
    ts->invalidate_all(true);  // files and tiles: the next scene reads its images afresh
    std::lock_guard<std::mutex> lock(mutex_);
    free_.push_back(ts);
  }

 private:
  std::mutex mutex_;
  std::vector<oiio::TextureSystem*> free_;
};

struct ImageTable::System {
  oiio::TextureSystem* ts = nullptr;
  std::vector<std::string> memory_names;
  System() : ts(TextureSystemPool::get().take()) {}
  ~System() {
    for (const std::string& name : memory_names) ts->invalidate(oiio::ustring(name), true);
    TextureSystemPool::get().give_back(ts);
    for (const std::string& name : memory_names) MemoryRegistry::get().remove(name);
  }
};

ImageTable::ImageTable(float max_memory_mb)
    : system_(std::make_unique<System>()), max_memory_mb_(max_memory_mb), tiles_(std::make_unique<TileCache>()) {
  oiio::TextureSystem* ts = system_->ts;
  ts->attribute("automip", 1);
  ts->attribute("autotile", 64);
  ts->attribute("gray_to_rgb", 0);  // the channel expansion below is Cycles'
  ts->attribute("max_memory_MB", max_memory_mb);
  ts->attribute("accept_untiled", 1);
  ts->attribute("accept_unmipped", 1);
  // One MIP level per lookup instead of two blended (OIIO's stochastic MIP selection, bit 1):
  // level k + 1 is read with probability equal to its trilinear weight, so a pixel's average
  // over its samples is the trilinear filter's at half the texel reads (a path tracer averages
  // many lookups per pixel anyway). bench/textures_speed.py measured it.
  ts->attribute("stochastic", 1);
}

ImageTable::~ImageTable() = default;

void ImageTable::set_max_memory_mb(float mb) {
  std::lock_guard<std::mutex> lock(mutex_);
  max_memory_mb_ = mb;
  update_residency();
  apply_cache_limit();
}

int64_t ImageTable::cache_memory_bytes() const {
  long long bytes = 0;
  system_->ts->getattribute("stat:cache_memory_used", oiio::TypeDesc::INT64, &bytes);
  return int64_t(bytes) + resident_bytes_ + tiles_->bytes();
}

int ImageTable::tiled_levels(int32_t id) const {
  return id >= 0 && size_t(id) < images_.size() ? images_[size_t(id)]->tiled.count : 0;
}

int64_t ImageTable::tile_reads() const { return tiles_->reads(); }
int64_t ImageTable::tile_cache_bytes() const { return tiles_->bytes(); }

std::vector<std::string> ImageTable::warnings() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return warnings_;
}

int32_t ImageTable::add(const ImageDesc& desc) {
  std::lock_guard<std::mutex> lock(mutex_);
  const bool associate = associates(desc);
  const bool from_pixels = desc.pixels_f32 != nullptr || desc.pixels_u8 != nullptr;
  const std::string key = (from_pixels ? "pixels:" + desc.name + ":" + std::to_string(images_.size()) : "file:" + desc.path) +
                          (associate ? "" : ":straight") + ":" + std::to_string(int(desc.colorspace)) + ":" +
                          std::to_string(int(desc.alpha));
  for (size_t i = 0; i < images_.size(); ++i) {
    if (images_[i]->key == key) return int32_t(i);
  }
  auto image = std::make_unique<Image>();
  image->key = key;
  image->colorspace = desc.colorspace;
  image->alpha = desc.alpha;
  image->associated = associate;
  oiio::TextureSystem* ts = system_->ts;
  const std::string what = "image '" + desc.name + "'";
  image->what = what;

  std::vector<std::string> names;
  bool pixels_copied = false;  // the pixels are read from their tiled copy, a file
  if (from_pixels) {
    const int c = desc.channels;
    if (desc.width < 1 || desc.height < 1 || c < 1 || c > 4) {
      warnings_.push_back(what + " has no usable pixels (" + std::to_string(desc.width) + " x " +
                          std::to_string(desc.height) + " x " + std::to_string(c) + "); it renders magenta");
    } else {
      if (desc.pixels_f32 != nullptr) {
        // Once, here: the reader zeroes such pixels (MemoryImageInput), lookups never see them.
        const size_t n = size_t(desc.width) * size_t(desc.height) * size_t(c);
        warn_non_finite(what, desc.pixels_f32, n, c);
        image->finiteness_checked = true;
      }
      const std::string name = "morpho-memory://" + std::to_string(reinterpret_cast<uintptr_t>(this)) + "/" +
                               std::to_string(images_.size()) + "/" + desc.name;
      auto pixels = std::make_shared<MemoryPixels>();
      pixels->desc = desc;
      pixels->associate = associate;
      MemoryRegistry::get().add(name, pixels);
      system_->memory_names.push_back(name);
      ts->imagecache()->add_file(oiio::ustring(name), create_memory_input);
      names.push_back(name);
      // Large pixel arrays are read once into a tiled, MIP-mapped copy (shading/tiled_texture.h),
      // named by their content and how they are served.
      const size_t bytes = size_t(desc.width) * size_t(desc.height) * size_t(c) * (desc.pixels_u8 ? 1 : 4);
      const void* data = desc.pixels_u8 ? static_cast<const void*>(desc.pixels_u8) : static_cast<const void*>(desc.pixels_f32);
      const std::string content = std::to_string(content_hash(data, bytes)) + ":" + std::to_string(desc.width) + "x" +
                                  std::to_string(desc.height) + "x" + std::to_string(c) + (desc.pixels_u8 ? ":u8" : ":f32") +
                                  (associate ? ":associated" : ":straight") + (desc.pixels_premultiplied ? ":premultiplied" : "");
      const TiledTexture tiled = tiled_texture_for_pixels(ts->imagecache(), name, desc.name, content,
                                                          (long long)desc.width * (long long)desc.height);
      if (!tiled.problem.empty()) warnings_.push_back(what + ": " + tiled.problem);
      if (tiled.converted) {
        names = {tiled.path};
        pixels_copied = true;
      }
    }
  } else if (!desc.tiles.empty()) {
    for (int tile : desc.tiles) names.push_back(udim_path(desc.path, tile));
    image->tiles = desc.tiles;
  } else {
    names.push_back(desc.path);
  }
  if (!from_pixels) {
    // The ImageCache keeps one entry per file name: its alpha is associated or not for every use.
    for (const std::string& name : names) {
      const auto it = std::find_if(file_association_.begin(), file_association_.end(), [&](auto& f) { return f.first == name; });
      if (it == file_association_.end()) {
        file_association_.push_back({name, associate});
      } else if (it->second != associate) {
        warnings_.push_back(what + ": '" + name + "' is also used with other alpha or colour space settings; "
                            "its alpha is read as for the first use");
      }
    }
  }

  oiio::ImageSpec config;
  if (!associate) config.attribute("oiio:UnassociatedAlpha", 1);  // keep straight alpha as stored
  for (std::string& name : names) {
    if (!from_pixels) {
      // Large scanline files are read from a tiled, MIP-mapped copy (shading/tiled_texture.h).
      const TiledTexture tiled = tiled_texture_for(name, associate);
      if (!tiled.problem.empty()) warnings_.push_back(what + ": " + tiled.problem);
      name = tiled.path;
    }
    const oiio::ustring uname(name);
    if (!from_pixels || pixels_copied) ts->imagecache()->add_file(uname, nullptr, &config);
    oiio::ImageSpec spec;
    oiio::TextureSystem::TextureHandle* handle = nullptr;
    if (name.empty()) {
      warnings_.push_back(what + " has no file path; it renders magenta");
    } else if (!ts->get_imagespec(uname, 0, spec) || spec.width < 1 || spec.height < 1 || spec.nchannels < 1) {
      std::string error = ts->geterror();
      error = error.substr(0, error.find('\n'));  // OIIO repeats itself on further lines
      if (error.empty()) error = "it has no pixels";
      warnings_.push_back(what + ": cannot read '" + name + "' (" + error + "); it renders magenta");
    } else {
      handle = ts->get_texture_handle(uname);
    }
    image->handles.push_back(handle);
    image->channels.push_back(handle ? std::min(spec.nchannels, 4) : 0);
    if (handle != nullptr) {
      image->file_bytes += int64_t(spec.width) * int64_t(spec.height) * int64_t(spec.nchannels) * int64_t(spec.format.size()) * 4 / 3;
    }
    if (handle != nullptr && names.size() == 1 && image->tiles.empty() && spec.x == 0 && spec.y == 0 && spec.z == 0 &&
        spec.depth <= 1 && spec.full_width == spec.width && spec.full_height == spec.height) {
      // Its levels, held in memory when the limit allows (update_residency, at set_max_memory_mb).
      image->levels_u8 = spec.format == oiio::TypeDesc::UINT8;
      if (!from_pixels || pixels_copied) image->file = name, image->file_unassociated = !associate;
      oiio::ImageSpec level_spec = spec;
      for (int m = 0; m == 0 || ts->imagecache()->get_imagespec(uname, level_spec, 0, m); ++m) {
        if (level_spec.width < 1 || level_spec.height < 1 || level_spec.x != 0 || level_spec.y != 0) {
          image->levels.clear();
          break;
        }
        Image::Level level;
        level.width = level_spec.width, level.height = level_spec.height;
        image->levels.push_back(std::move(level));
      }
      image->pyramid_bytes.assign(image->levels.size() + 1, 0);
      for (size_t m = image->levels.size(); m-- > 0;) {
        image->pyramid_bytes[m] = image->pyramid_bytes[m + 1] + int64_t(image->levels[m].width) * int64_t(image->levels[m].height) *
                                                                     int64_t(image->channels[0]) * (image->levels_u8 ? 1 : 4);
      }
    }
  }
  if (image->handles.empty()) image->handles.push_back(nullptr), image->channels.push_back(0);
  images_.push_back(std::move(image));
  apply_cache_limit();
  return int32_t(images_.size() - 1);
}

bool ImageTable::make_resident(Image& image, int first) {
  // 8-bit files as bytes, the rest as float: what OIIO's tiles hold, converted as its lookups
  // convert them, so a direct read gives OIIO's values. Levels already held are kept.
  const int channels = image.channels[0];
  oiio::TextureSystem* ts = system_->ts;
  oiio::TextureOpt opt;
  const int last = image.resident() ? image.first_resident : int(image.levels.size());
  // Levels the file holds (a tiled, MIP-mapped file: its tiled copy) are read from it directly,
  // as OIIO's cache would read their tiles (same alpha association), at a third of the CPU time of
  // get_texels through the cache (whose tiles they would also displace); the levels OIIO makes
  // itself (automip of an untiled file) come from the cache.
  std::unique_ptr<oiio::ImageInput> in;
  if (!image.file.empty()) {
    oiio::ImageSpec config;
    if (image.file_unassociated) config.attribute("oiio:UnassociatedAlpha", 1);
    in = oiio::ImageInput::open(image.file, &config);
  }
  for (int m = first; m < last; ++m) {
    Image::Level& level = image.levels[size_t(m)];
    const size_t count = size_t(level.width) * size_t(level.height) * size_t(channels);
    const oiio::TypeDesc format = image.levels_u8 ? oiio::TypeDesc::UINT8 : oiio::TypeDesc::FLOAT;
    void* data = nullptr;
    if (image.levels_u8) {
      level.texels_u8.resize(count);
      data = level.texels_u8.data();
    } else {
      level.texels_f32.resize(count);
      data = level.texels_f32.data();
    }
    if (in && in->seek_subimage(0, m) && in->spec().width == level.width && in->spec().height == level.height &&
        in->spec().x == 0 && in->spec().y == 0 && in->spec().nchannels >= channels &&
        in->read_image(0, m, 0, channels, format, data)) {
      continue;
    }
    if (in) (void)in->geterror();
    bool read = false;
    if (image.levels_u8) {
      level.texels_u8.resize(count);
      read = ts->get_texels(image.handles[0], ts->get_perthread_info(), opt, m, 0, level.width, 0, level.height, 0, 1, 0,
                            channels, oiio::TypeDesc::UINT8, level.texels_u8.data());
    } else {
      level.texels_f32.resize(count);
      read = ts->get_texels(image.handles[0], ts->get_perthread_info(), opt, m, 0, level.width, 0, level.height, 0, 1, 0,
                            channels, oiio::TypeDesc::FLOAT, level.texels_f32.data());
    }
    if (!read) {
      (void)ts->geterror();
      release_resident(image);
      image.pyramid_bytes.clear();  // not again
      return false;
    }
  }
  image.first_resident = first;
  if (!image.finiteness_checked && first == 0 && !image.levels[0].texels_f32.empty()) {
    // A file's float level 0 is scanned once, when first held in memory (lookups zero such
    // texels); files whose level 0 is not held are not scanned.
    warn_non_finite(image.what, image.levels[0].texels_f32.data(), image.levels[0].texels_f32.size(), channels);
    image.finiteness_checked = true;
  }
  return true;
}

void ImageTable::warn_non_finite(const std::string& what, const float* values, size_t count, int channels) {
  size_t bad = 0;
  for (size_t i = 0; i < count; i += size_t(channels)) {
    bool finite = true;
    for (int c = 0; c < channels; ++c) finite &= std::isfinite(values[i + size_t(c)]);
    bad += finite ? 0 : 1;
  }
  if (bad > 0) {
    warnings_.push_back(what + " has " + std::to_string(bad) + " texel" + (bad == 1 ? "" : "s") +
                        " with NaN or infinite values; they render black");
  }
}

void ImageTable::release_resident(Image& image) {
  for (Image::Level& level : image.levels) {
    std::vector<float>().swap(level.texels_f32);
    std::vector<uint8_t>().swap(level.texels_u8);
  }
  image.first_resident = -1;
}

void ImageTable::update_residency() {
  // In the order the images were added: each holds its coarsest levels, from the finest level
  // whose pyramid fits the per-image cap and what is left of the budget (at least
  // kResidentMinBytes of it, or the whole pyramid).
  const int64_t budget = int64_t(double(max_memory_mb_) * kResidentShare * 1024.0 * 1024.0);
  resident_bytes_ = 0;
  for (const auto& image : images_) {
    int first = -1;
    const int count = image->pyramid_bytes.empty() ? 0 : int(image->levels.size());
    for (int m = 0; m < count && first < 0; ++m) {
      const int64_t bytes = image->pyramid_bytes[size_t(m)];
      const int64_t texels = int64_t(image->levels[size_t(m)].width) * int64_t(image->levels[size_t(m)].height);
      if (bytes <= kResidentMaxBytes && texels <= kResidentMaxTexels && resident_bytes_ + bytes <= budget &&
          (bytes >= kResidentMinBytes || m == 0)) {
        first = m;
      }
    }
    if (oiio_only_) first = -1;
    if (first >= 0 && image->resident() && image->first_resident < first) release_resident(*image);
    if (first >= 0 && make_resident(*image, first)) {
      resident_bytes_ += image->pyramid_bytes[size_t(first)];
    } else if (image->resident()) {
      release_resident(*image);
    }
    choose_kind_lookups(*image);
  }
  // The levels not held whole, read tile by tile from the file (when it is tiled and MIP-mapped:
  // a tiled copy) through the table's own tile cache; the cache is remade only when they change,
  // so that a render after the same settings keeps the tiles of the one before.
  bool same = tiles_->levels() > 0;
  std::vector<int> ends;
  for (const auto& image : images_) {
    const int end = oiio_only_ || image->file.empty() || image->pyramid_bytes.empty() ? 0
                    : image->resident()                                                 ? image->first_resident
                                                                                        : int(image->levels.size());
    ends.push_back(end);
    same = same && image->tiled.plan == end;
  }
  if (same) return;
  tiles_->clear();
  tile_budget_ = -1;
  for (size_t i = 0; i < images_.size(); ++i) {
    Image& image = *images_[i];
    image.tiled = TiledLevels();
    image.tiled.plan = ends[i];
    if (ends[i] > 0) {
      make_tiled_levels(*tiles_, image.file, image.file_unassociated, image.channels[0], image.levels_u8, image.levels, ends[i],
                        image.tiled);
    }
  }
}

bool ImageTable::resident(int32_t id) const { return first_resident_level(id) >= 0; }

int ImageTable::first_resident_level(int32_t id) const {
  return id >= 0 && size_t(id) < images_.size() ? images_[size_t(id)]->first_resident : -1;
}

std::shared_ptr<const HeldImage> ImageTable::held_image(int32_t id) const {
  if (id < 0 || size_t(id) >= images_.size()) return nullptr;
  const Image& image = *images_[size_t(id)];
  if (image.first_resident != 0 || !image.tiles.empty() || image.handles.size() != 1 || image.handles[0] == nullptr) {
    return nullptr;
  }
  struct Copies {
    std::vector<std::vector<float>> f32;
    std::vector<std::vector<uint8_t>> u8;
  };
  auto copies = std::make_shared<Copies>();
  auto held = std::make_shared<HeldImage>();
  held->levels_u8 = image.levels_u8;
  held->meaning = {image.channels[0], image.colorspace, image.alpha, image.associated};
  for (const Image::Level& l : image.levels) {
    HeldImage::Level level;
    level.width = l.width, level.height = l.height;
    if (image.levels_u8) level.texels_u8 = copies->u8.emplace_back(l.texels_u8).data();
    else level.texels_f32 = copies->f32.emplace_back(l.texels_f32).data();
    held->levels.push_back(level);
  }
  held->owner = copies;
  return held;
}

void ImageTable::apply_cache_limit() {
  // What the limit covers besides OIIO's tiles, and its split (shading/image_table_tiles.h).
  TextureHoldings held;
  held.resident_bytes = resident_bytes_;
  for (const auto& image : images_) {
    for (const auto* handle : image->handles) held.files += handle != nullptr;
    if (!image->levels.empty()) held.reader_bytes += tiled_reader_bytes(image->tiled, image->levels[0].width, image->levels[0].height);
    if (image->pyramid_bytes.empty()) {
      held.oiio_bytes += std::max<int64_t>(image->file_bytes, 1);  // OIIO serves all of it
      continue;
    }
    const int64_t total = image->pyramid_bytes[0];
    const int64_t resident = image->resident() ? image->pyramid_bytes[size_t(image->first_resident)] : 0;
    const int64_t tiled = image->tiled.count > 0 ? total - image->pyramid_bytes[size_t(image->tiled.count)] : 0;
    held.tiled_bytes += tiled;
    held.oiio_bytes += std::max<int64_t>(total - resident - tiled, 0);
  }
  const TextureBudget budget = split_texture_budget(max_memory_mb_, held);
  system_->ts->attribute("max_memory_MB", budget.oiio_mb);
  if (tiles_->levels() > 0 && budget.tile_bytes != tile_budget_) {
    tiles_->configure(budget.tile_bytes);
    tile_budget_ = budget.tile_bytes;
  }
}

void ImageTable::lookup(int32_t id, const TextureLookup& at, float rgba[4]) const {
  if (id < 0 || size_t(id) >= images_.size()) {
    std::copy_n(kMissing, 4, rgba);
    return;
  }
  const Image& image = *images_[size_t(id)];
  if (const KindLookup kind = image.kind[size_t(at.interpolation)][size_t(at.extension)]) {
    kind(*this, image, at.u, 1.0f - at.v, at, rgba);  // a held non-UDIM image: (s, t) as below
    return;
  }
  lookup_general(image, at, rgba);
}

// Out of line: inlined into lookup, its frame (the probes' arrays) was set up before the kind's
// test, ~40 instructions a kind lookup (callgrind, the textured room).
[[gnu::noinline]] void ImageTable::lookup_general(const Image& image, const TextureLookup& at, float rgba[4]) const {
  float u = at.u, v = at.v;
  size_t tile = 0;
  if (!image.tiles.empty()) {
    // UDIM: tile 1001 + 10 * row + column, coordinates relative to it (Cycles' svm_node_tex_image).
    const int tx = int(u), ty = int(v);
    const auto it = (u >= 0.0f && v >= 0.0f && tx < 10) ? std::find(image.tiles.begin(), image.tiles.end(), 1001 + 10 * ty + tx)
                                                         : image.tiles.end();
    if (it == image.tiles.end()) {
      std::copy_n(kMissing, 4, rgba);
      return;
    }
    tile = size_t(it - image.tiles.begin());
    u -= float(tx);
    v -= float(ty);
  }
  lookup_tile(image, tile, u, 1.0f - v, at, rgba);  // OIIO's t = 0 is the top row
}

bool ImageTable::lookup_oiio(const Image& image, size_t tile, float s, float t, const TextureLookup& at, float rnd,
                             float texel[4]) const {
  std::fill_n(texel, 4, 0.0f);  // a tiled read may have added some probes before it failed
  oiio::TextureSystem* ts = system_->ts;
  oiio::TextureOpt opt;
  opt.swrap = opt.twrap = wrap_of(at.extension);
  opt.interpmode = interp_of(at.interpolation);
  opt.fill = 0.0f;
  opt.rnd = rnd;
  if (!ts->texture(image.handles[tile], ts->get_perthread_info(), opt, s, t, at.dudx, -at.dvdx, at.dudy, -at.dvdy,
                   image.channels[tile], texel)) {
    (void)ts->geterror();
    return false;
  }
  return true;
}

}  // namespace morpho
