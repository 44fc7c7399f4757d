// A scene's image textures as the core sees them: an ImageTable (shading/image_table.h) that lives
// in the OpenImageIO plugin (base/oiio_plugin.h), made on the scene's first image, so that scenes
// without image textures never load OpenImageIO. The same operations as ImageTable's.
#pragma once

#include <cstdint>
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

 private:
  const OiioApi* api_;
  ImageTable* table_;
};

}  // namespace morpho
