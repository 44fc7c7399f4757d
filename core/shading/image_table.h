// The images of a scene's shader programs, read through one OpenImageIO TextureSystem per scene
// (shared by every material and thread; per-thread state from get_perthread_info): mip-mapped,
// filtered lookups with derivatives, a cache bounded by max_memory_MB, automip for untiled
// files. Files are read by OIIO from their paths (UDIM tiles included); packed and generated
// images arrive as pixel arrays and are served from memory by a custom ImageInput. Each image's
// coarsest MIP levels, as the limit allows, are also held in memory and read directly by the
// lookups OIIO would make from them (its level choice and probes reproduced, its values within
// 2e-6), as Cycles reads its fully loaded images: no cache lookups on a floor seen to the horizon.
//
// Colour and alpha follow Cycles 3.4 (scene/image.cpp, kernel/svm/image.h): sRGB images are
// decoded after the lookup (Cycles' compress_as_srgb), Filmic Log likewise through its inverse
// allocation; colour images are premultiplied when read (OIIO associates straight alpha, as Cycles
// does) unless they are data (Non-Color) or their alpha is Channel Packed or None; 1-channel images
// are grey, 2-channel grey + alpha, 3-channel opaque. A missing, unreadable or empty image is
// Cycles' magenta (1, 0, 1, 1) with a warning naming it; never an exception at render time.
#pragma once

#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

namespace morpho {

class TileCache;
struct HeldImage;
struct ImageKindLookups;

enum class ImageColorSpace { Linear, Srgb, FilmicLog, NonColor };
enum class ImageAlpha { Straight, Premultiplied, ChannelPacked, None };
enum class TextureInterpolation { Linear, Closest, Cubic };
enum class TextureExtension { Repeat, Extend, Clip };

struct ImageDesc {
  std::string name;  // Blender's image name, for messages
  // A file: its path, "<UDIM>" standing for the tile number when `tiles` lists UDIM tiles.
  std::string path;
  std::vector<int> tiles;
  // Or pixels (packed, generated): rows bottom-up as Blender stores them, float or 8-bit.
  std::shared_ptr<const void> pixels;  // keeps the caller's buffer alive
  const float* pixels_f32 = nullptr;
  const uint8_t* pixels_u8 = nullptr;
  int width = 0, height = 0, channels = 0;
  bool pixels_premultiplied = false;  // Blender's float buffers are; its byte buffers are straight
  ImageColorSpace colorspace = ImageColorSpace::Srgb;
  ImageAlpha alpha = ImageAlpha::Straight;
};

// Where and how to look up: (u, v) with v = 0 at the image's bottom (Blender's UV convention)
// and the derivatives of (u, v) across one pixel's footprint.
struct TextureLookup {
  float u = 0, v = 0;
  float dudx = 0, dvdx = 0, dudy = 0, dvdy = 0;
  TextureInterpolation interpolation = TextureInterpolation::Linear;
  TextureExtension extension = TextureExtension::Repeat;
  bool unassociate_alpha = false;  // the node's Alpha output is used: Color is straight
};

class ImageTable {
 public:
  explicit ImageTable(float max_memory_mb = 1024.0f);
  ~ImageTable();
  ImageTable(const ImageTable&) = delete;
  ImageTable& operator=(const ImageTable&) = delete;

  // Adds an image (the same file with the same settings is shared). A problem becomes a warning
  // and the magenta image.
  int32_t add(const ImageDesc& desc);
  size_t size() const { return images_.size(); }
  // RGBA in scene-linear colour, finite.
  void lookup(int32_t id, const TextureLookup& at, float rgba[4]) const;
  // Texture cache limit; applies to the lookups that follow (not to be called while lookups run).
  // Each image's coarsest MIP levels, as many as fit a quarter of it (all images together, at
  // most 16 MiB each), are read into memory here.
  void set_max_memory_mb(float mb);
  float max_memory_mb() const { return max_memory_mb_; }
  // Bytes the texture cache holds now (OIIO's stat:cache_memory_used) plus the resident levels.
  int64_t cache_memory_bytes() const;
  // Whether some of image `id`'s levels are held in memory, and the finest of them (-1: none;
  // tests, diagnostics).
  bool resident(int32_t id) const;
  int first_resident_level(int32_t id) const;
  // How many of image `id`'s finest levels are read tile by tile through the table's own tile
  // cache (shading/tile_cache.h) rather than OIIO's (tests, diagnostics), and that cache's tile
  // reads and bytes.
  int tiled_levels(int32_t id) const;
  // Image `id`'s levels, copied, when this table holds every one of them (a non-UDIM image whose
  // first resident level is 0, at the limit last set), else null: its lookups through
  // lookup_held (shading/held_image.h) give this table's bits without OpenImageIO.
  std::shared_ptr<const HeldImage> held_image(int32_t id) const;
  int64_t tile_reads() const;
  int64_t tile_cache_bytes() const;
  // Every lookup through OIIO's TextureSystem, none made here (the reference the tests compare the
  // direct reads with). Before set_max_memory_mb.
  void set_oiio_only(bool only) { oiio_only_ = only; }
  // Every lookup through the general path, none through a lookup specialised for its image's kind
  // (shading/held_lookup_kind.h; the reference the tests compare those with). Before
  // set_max_memory_mb. kind_lookups: whether image `id`'s lookups have a specialised one (tests).
  void set_kind_lookups(bool on) { kind_lookups_ = on; }
  bool kind_lookups(int32_t id) const;
  std::vector<std::string> warnings() const;

  struct Image;
  // A lookup specialised for an image's kind (texel type, channels, colour decode, interpolation,
  // extension), chosen when its levels are held (choose_kind_lookups); (s, t) = (u, 1 - v), OIIO's.
  using KindLookup = void (*)(const ImageTable& table, const Image& image, float s, float t, const TextureLookup& at, float rgba[4]);
  // Image `id`'s kind lookups by [interpolation][extension] (null where it has none: lookup's
  // general path) and the image they read, as lookup would choose them, so that a caller
  // (shading/images.h) can call them without lookup's dispatch. Valid until the next
  // set_max_memory_mb (where residency, and so the kinds, change) or add.
  void kind_lookups_of(int32_t id, ImageKindLookups& out) const;

 private:
  template <class T, int kChannels, bool kSrgb, TextureInterpolation kInterp, TextureExtension kExt>
  static void lookup_of_kind(const ImageTable& table, const Image& image, float s, float t, const TextureLookup& at, float rgba[4]);
  template <class T, int kChannels, bool kSrgb>
  static void choose_kind_lookups_of(Image& image);
  void choose_kind_lookups(Image& image) const;
  // The general lookup's steps after the probes (a level not held: tile by tile or through OIIO).
  template <class Probes>
  bool read_probes(const Image& image, const Probes& probes, float s, float t, const TextureLookup& at, float texel[4]) const;
  template <class Probes>
  void lookup_not_held(const Image& image, const Probes& probes, float s, float t, const TextureLookup& at, float rnd,
                       float rgba[4]) const;
  void lookup_general(const Image& image, const TextureLookup& at, float rgba[4]) const;
  bool lookup_oiio(const Image& image, size_t tile, float s, float t, const TextureLookup& at, float rnd, float texel[4]) const;
  void lookup_tile(const Image& image, size_t tile, float s, float t, const TextureLookup& at, float rgba[4]) const;
  bool read_resident(const Image& image, float s, float t, const TextureLookup& at, float rnd, float texel[4]) const;
  bool make_resident(Image& image, int first);
  void release_resident(Image& image);
  // A warning naming the image when any of its `count` / `channels` pixels has a NaN or Inf.
  void warn_non_finite(const std::string& what, const float* values, size_t count, int channels);
  void update_residency();
  void apply_cache_limit();

  struct System;
  std::unique_ptr<System> system_;
  std::vector<std::unique_ptr<Image>> images_;
  std::vector<std::string> warnings_;
  std::vector<std::pair<std::string, bool>> file_association_;  // OIIO reads a file one way
  float max_memory_mb_;
  int64_t resident_bytes_ = 0;  // MIP levels held beside OIIO's cache, inside the limit
  std::unique_ptr<TileCache> tiles_;  // the finer levels' tiles, beside OIIO's cache, inside the limit
  int64_t tile_budget_ = -1;
  bool oiio_only_ = false;
  bool kind_lookups_ = true;
  mutable std::mutex mutex_;
};

// ImageTable::kind_lookups_of's answer for one image.
struct ImageKindLookups {
  ImageTable::KindLookup kind[3][3] = {};  // [interpolation][extension]
  const ImageTable::Image* image = nullptr;
};

}  // namespace morpho
