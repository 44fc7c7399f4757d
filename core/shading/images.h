// A scene's image textures as the core sees them: an ImageTable (shading/image_table.h) that lives
// in the OpenImageIO plugin (base/oiio_plugin.h), made on the scene's first image, so that scenes
// without image textures never load OpenImageIO. The same operations as ImageTable's.
#pragma once

#include <cstdint>
#include <mutex>
#include <string>
#include <vector>

#include "shading/image_table.h"

namespace morpho {

struct OiioApi;

class Images {
 public:
  // Loads the plugin if this is the process's first; throws InputError when it cannot be loaded.
  explicit Images(float max_memory_mb = 1024.0f);
  ~Images();
  Images(const Images&) = delete;
  Images& operator=(const Images&) = delete;

  int32_t add(const ImageDesc& desc);
  void lookup(int32_t id, const TextureLookup& at, float rgba[4]) const;
  void set_max_memory_mb(float mb);
  int64_t cache_memory_bytes() const;
  std::vector<std::string> warnings() const;
  // What image `id` is made of, for caches of what is computed from it (render/lights/world_map.h):
  // a file's path (each UDIM tile's) with its size and modification time, or a pixel array's
  // content hash, and the colour space and alpha settings. Computed on the first call.
  std::string version(int32_t id) const;

 private:
  const OiioApi* api_;
  ImageTable* table_;
  std::vector<ImageDesc> descs_;  // by id: the first desc added as it (the pixels kept alive)
  mutable std::vector<std::string> versions_;
  mutable std::mutex versions_mutex_;
};

}  // namespace morpho
