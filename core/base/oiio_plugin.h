// The core's OpenImageIO side (image textures: shading/image_table, shading/tiled_texture; the
// spectral EXR: render/spectral_exr) is built as a plugin of its own, libmorpho_oiio.so, installed
// next to the module (build/python, the add-on's folder) and loaded (dlopen) on first use: a
// process whose scenes have no image textures and that writes no spectral EXR never loads
// OpenImageIO and the ~250 libraries it links (0.5 CPU s of loader time per process; a farm
// tile's whole start was 0.67 s of it).
//
// The plugin is looked for at $MORPHO_OIIO_PLUGIN when set, else next to the file that holds the
// core (the module, or a test executable), else by its name (a library already loaded, the
// executable's RUNPATH). It must come from the same build as the core (kOiioApiVersion and the
// table's size are checked).
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <utility>
#include <vector>

namespace morpho {

class ImageTable;
struct ImageDesc;
struct TextureLookup;
struct ExrLayer;
struct ExrWindow;
struct HeldImage;
struct ImageKindLookups;

constexpr uint32_t kOiioApiVersion = 3;
constexpr const char* kOiioPluginName = "libmorpho_oiio.so";

// What the plugin serves: plain functions over its own objects. No exception crosses the
// boundary (the plugin returns error messages; the core throws them as InputError).
struct OiioApi {
  uint32_t version = kOiioApiVersion;
  uint32_t size = sizeof(OiioApi);
  ImageTable* (*new_image_table)(float max_memory_mb, std::string* error);
  void (*delete_image_table)(ImageTable*);
  int32_t (*add_image)(ImageTable*, const ImageDesc&, std::string* error);
  void (*lookup)(const ImageTable*, int32_t id, const TextureLookup&, float rgba[4]);
  void (*set_max_memory_mb)(ImageTable*, float mb);
  int64_t (*cache_memory_bytes)(const ImageTable*);
  std::vector<std::string> (*warnings)(const ImageTable*);
  // render/spectral_exr.h write_spectral_exr; returns "" or the error.
  std::string (*write_spectral_exr)(const std::string& path, int width, int height, std::span<const float> rgba,
                                    std::span<const float> spectrum, const std::vector<float>& wavelengths_nm,
                                    bool rows_bottom_up, std::span<const ExrLayer> layers,
                                    const std::vector<std::pair<std::string, std::string>>& attributes,
                                    const ExrWindow& window);
  // ImageTable::held_image: the image's levels when the table holds all of them, else null.
  std::shared_ptr<const HeldImage> (*held_image)(const ImageTable*, int32_t id);
  // ImageTable::kind_lookups_of: the image's specialised lookups, for the core to call directly.
  void (*kind_lookups_of)(const ImageTable*, int32_t id, ImageKindLookups& out);
};

// The plugin's table, loading it on the first call (thread-safe). Throws InputError saying what
// needs it, where it was looked for and why it could not be loaded.
const OiioApi& oiio_api(const char* needed_for);

// Whether this process has loaded the plugin (diagnostics and tests); loads nothing.
bool oiio_plugin_loaded();

}  // namespace morpho

// The plugin's one exported symbol.
extern "C" const morpho::OiioApi* morpho_oiio_api();
