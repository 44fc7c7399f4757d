#include "shading/images.h"

#include <algorithm>
#include <filesystem>

#include "base/content_hash.h"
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
  if (id >= 0 && size_t(id) >= descs_.size()) {
    std::lock_guard<std::mutex> lock(versions_mutex_);
    descs_.resize(size_t(id) + 1);
    versions_.resize(size_t(id) + 1);
    descs_[size_t(id)] = desc;
  }
  return id;
}

namespace {

void add_file_version(ContentHash& h, const std::string& path) {
  std::error_code error;
  const auto size = std::filesystem::file_size(path, error);
  h.add(path).add(error ? uintmax_t(0) : size);
  const auto time = std::filesystem::last_write_time(path, error);
  h.add(error ? int64_t(0) : int64_t(time.time_since_epoch().count()));
}

}  // namespace

std::string Images::version(int32_t id) const {
  std::lock_guard<std::mutex> lock(versions_mutex_);
  if (id < 0 || size_t(id) >= descs_.size()) return "none";
  std::string& version = versions_[size_t(id)];
  if (!version.empty()) return version;
  const ImageDesc& d = descs_[size_t(id)];
  ContentHash h;
  h.add(d.colorspace).add(d.alpha);
  if (d.pixels_f32 != nullptr || d.pixels_u8 != nullptr) {
    const size_t count = size_t(std::max(d.width, 0)) * size_t(std::max(d.height, 0)) * size_t(std::max(d.channels, 0));
    h.add(d.width).add(d.height).add(d.channels).add(d.pixels_premultiplied).add(d.pixels_u8 != nullptr);
    if (d.pixels_u8 != nullptr) h.bytes(d.pixels_u8, count);
    else h.bytes(d.pixels_f32, count * sizeof(float));
  } else if (d.tiles.empty()) {
    add_file_version(h, d.path);
  } else {
    for (const int tile : d.tiles) {
      std::string path = d.path;
      if (const size_t at = path.find("<UDIM>"); at != std::string::npos) path.replace(at, 6, std::to_string(tile));
      add_file_version(h.add(tile), path);
    }
  }
  version = std::to_string(h.value());
  return version;
}

void Images::lookup(int32_t id, const TextureLookup& at, float rgba[4]) const { api_->lookup(table_, id, at, rgba); }

void Images::set_max_memory_mb(float mb) { api_->set_max_memory_mb(table_, mb); }

int64_t Images::cache_memory_bytes() const { return api_->cache_memory_bytes(table_); }

std::vector<std::string> Images::warnings() const { return api_->warnings(table_); }

}  // namespace morpho
