#include "shading/images.h"

#include "base/error.h"
#include "base/oiio_plugin.h"

namespace morpho {

Images::Images(float max_memory_mb) : api_(&oiio_api("image textures")), table_(nullptr) {
  std::string error;
  table_ = api_->new_image_table(max_memory_mb, &error);
  if (table_ == nullptr) throw InputError("image textures: " + error);
}

Images::~Images() { api_->delete_image_table(table_); }

int32_t Images::add(const ImageDesc& desc) {
  std::string error;
  const int32_t id = api_->add_image(table_, desc, &error);
  if (!error.empty()) throw InputError("image '" + desc.name + "': " + error);
  return id;
}

void Images::lookup(int32_t id, const TextureLookup& at, float rgba[4]) const { api_->lookup(table_, id, at, rgba); }

void Images::set_max_memory_mb(float mb) { api_->set_max_memory_mb(table_, mb); }

int64_t Images::cache_memory_bytes() const { return api_->cache_memory_bytes(table_); }

std::vector<std::string> Images::warnings() const { return api_->warnings(table_); }

}  // namespace morpho
