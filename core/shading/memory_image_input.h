// Packed and generated images (Blender's pixel arrays) served to OpenImageIO's ImageCache as if
// they were files: a custom ImageInput ("morpho_memory") reads the array registered under the
// file name it is asked to open. OIIO's creator of an ImageInput is a plain function without
// arguments, so the arrays are found through a process-wide registry by name. Rows are turned
// top-down (OIIO's row 0 is the top, Blender's the bottom) and alpha associated as Cycles does
// when it loads such an image (util_image_multiply_native for bytes; float buffers as stored,
// premultiplied, or unpremultiplied for a straight use); a float pixel with a NaN or Inf is 0,
// as in Cycles' loader. Only the OIIO plugin (libmorpho_oiio.so) includes it.
#pragma once

#include <OpenImageIO/imageio.h>

#include <map>
#include <memory>
#include <mutex>
#include <string>

#include "shading/image_table.h"

namespace morpho {

struct MemoryPixels {
  ImageDesc desc;  // its pixels kept alive by desc.pixels
  bool associate = false;  // served premultiplied (ImageTable's `associates`)
};

class MemoryRegistry {
 public:
  static MemoryRegistry& get();
  void add(const std::string& name, std::shared_ptr<const MemoryPixels> pixels);
  void remove(const std::string& name);
  std::shared_ptr<const MemoryPixels> find(const std::string& name);

 private:
  std::mutex mutex_;
  std::map<std::string, std::shared_ptr<const MemoryPixels>> entries_;
};

// The creator to pass to ImageCache::add_file for a name registered in MemoryRegistry.
OIIO::ImageInput* create_memory_input();

}  // namespace morpho
