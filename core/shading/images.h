// A scene's image textures as the core sees them: an ImageTable (shading/image_table.h) that lives
// in the OpenImageIO plugin (base/oiio_plugin.h), made on the scene's first image the core does
// not hold itself, so that scenes without image textures never load OpenImageIO; and the images
// a farm tile was given as their held MIP levels (shading/held_image.h: keep_held_image), read
// without the plugin. The same operations as ImageTable's.
#pragma once

#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "shading/image_table.h"

namespace morpho {

struct OiioApi;
struct HeldImage;

class Images {
 public:
  // Loads nothing: the plugin is loaded by the first image that is not held (add).
  explicit Images(float max_memory_mb = 1024.0f);
  ~Images();
  Images(const Images&) = delete;
  Images& operator=(const Images&) = delete;

  // Throws InputError when the plugin is needed and cannot be loaded.
  int32_t add(const ImageDesc& desc);
  // A held image's kind lookup is called here, directly (inlined into the Image Texture
  // operation): the chain Images::lookup -> the plugin's entry -> ImageTable::lookup -> the kind's
  // function cost ~45 instructions a lookup of the ~900 (callgrind, the textured room); the rest
  // takes the table's own lookup.
  void lookup(int32_t id, const TextureLookup& at, float rgba[4]) const {
    if (size_t(id) < entries_.size()) {
      const Entry& e = entries_[size_t(id)];
      if (const ImageTable::KindLookup kind = e.kinds.kind[size_t(at.interpolation)][size_t(at.extension)]) {
        kind(*table_, *e.kinds.image, at.u, 1.0f - at.v, at, rgba);  // (s, t) as ImageTable::lookup gives them
        return;
      }
    }
    lookup_general(id, at, rgba);
  }
  void set_max_memory_mb(float mb);
  int64_t cache_memory_bytes() const;
  std::vector<std::string> warnings() const;
  // What image `id` is made of, for caches of what is computed from it (render/lights/world_map.h):
  // a file's path (each UDIM tile's) with its size and modification time, or a pixel array's
  // content hash, and the colour space and alpha settings. Computed on the first call.
  std::string version(int32_t id) const;
  size_t size() const { return entries_.size(); }
  // Image `id`'s levels when the table holds every one of them at the limit last set (a held
  // image: itself), else null (a farm's export: what its tiles need to read it without OIIO).
  std::shared_ptr<const HeldImage> held_image(int32_t id) const;
  // Whether this scene's images have loaded the plugin (tests, diagnostics).
  bool uses_plugin() const { return table_ != nullptr; }

 private:
  void open_table();
  void lookup_general(int32_t id, const TextureLookup& at, float rgba[4]) const;
  // Each table image's kind lookups, as the table chose them at the last set_max_memory_mb.
  void refresh_kinds();
  std::string version_of(const ImageDesc& d) const;
  struct Entry {
    std::shared_ptr<const HeldImage> held;  // or the table's image:
    int32_t table_id = -1;
    ImageKindLookups kinds;  // none until set_max_memory_mb
  };
  float max_memory_mb_;
  const OiioApi* api_ = nullptr;
  ImageTable* table_ = nullptr;
  std::vector<Entry> entries_;  // by id
  std::vector<ImageDesc> descs_;  // by id: the first desc added as it (the pixels kept alive)
  mutable std::vector<std::string> versions_;
  mutable std::mutex versions_mutex_;
};

}  // namespace morpho
