// The OpenImageIO plugin's entry (base/oiio_plugin.h): built into libmorpho_oiio.so with
// shading/image_table*.cpp, shading/memory_image_input.cpp, shading/tile_cache.cpp,
// shading/tiled_texture.cpp and render/spectral_exr.cpp, never into the core the module links.
#include <exception>

#include "base/oiio_plugin.h"
#include "render/spectral_exr.h"
#include "shading/held_image.h"
#include "shading/image_table.h"

namespace morpho {
namespace {

ImageTable* new_image_table(float max_memory_mb, std::string* error) {
  try {
    return new ImageTable(max_memory_mb);
  } catch (const std::exception& e) {
    *error = e.what();
    return nullptr;
  }
}

int32_t add_image(ImageTable* table, const ImageDesc& desc, std::string* error) {
  try {
    return table->add(desc);
  } catch (const std::exception& e) {
    *error = e.what();
    return -1;
  }
}

std::string write_exr(const std::string& path, int width, int height, std::span<const float> rgba,
                      std::span<const float> spectrum, const std::vector<float>& wavelengths_nm, bool rows_bottom_up,
                      std::span<const ExrLayer> layers, const std::vector<std::pair<std::string, std::string>>& attributes,
                      const ExrWindow& window) {
  try {
    write_spectral_exr(path, width, height, rgba, spectrum, wavelengths_nm, rows_bottom_up, layers, attributes, window);
    return {};
  } catch (const std::exception& e) {
    return e.what();
  }
}

const OiioApi kApi = [] {
  OiioApi api;
  api.new_image_table = new_image_table;
  api.delete_image_table = [](ImageTable* table) { delete table; };
  api.add_image = add_image;
  api.lookup = [](const ImageTable* table, int32_t id, const TextureLookup& at, float rgba[4]) { table->lookup(id, at, rgba); };
  api.set_max_memory_mb = [](ImageTable* table, float mb) { table->set_max_memory_mb(mb); };
  api.cache_memory_bytes = [](const ImageTable* table) { return table->cache_memory_bytes(); };
  api.warnings = [](const ImageTable* table) { return table->warnings(); };
  api.write_spectral_exr = write_exr;
  api.held_image = [](const ImageTable* table, int32_t id) { return table->held_image(id); };
  api.kind_lookups_of = [](const ImageTable* table, int32_t id, ImageKindLookups& out) { table->kind_lookups_of(id, out); };
  return api;
}();

}  // namespace
}  // namespace morpho

extern "C" __attribute__((visibility("default"))) const morpho::OiioApi* morpho_oiio_api() { return &morpho::kApi; }
