#include "shading/images.h"

#include <algorithm>
#include <filesystem>

#include "base/content_hash.h"
#include "base/error.h"
#include "base/oiio_plugin.h"
#include "shading/held_image.h"

namespace morpho {

namespace {
constexpr float kMissing[4] = {1.0f, 0.0f, 1.0f, 1.0f};  // Cycles' TEX_IMAGE_MISSING_R/G/B/A, as the table's
}  // namespace

Images::Images(float max_memory_mb) : max_memory_mb_(max_memory_mb) {}

Images::~Images() {
  if (table_ != nullptr) api_->delete_image_table(table_);
}

void Images::open_table() {
  if (table_ != nullptr) return;
  api_ = &oiio_api("image textures");
  std::string error;
  table_ = api_->new_image_table(max_memory_mb_, &error);
  if (table_ == nullptr) throw InputError("image textures: " + error);
}

int32_t Images::add(const ImageDesc& desc) {
  Entry entry;
  std::string version;
  if (held_images_kept()) {  // a farm tile: the export's levels of this very image, if it gave them
    version = version_of(desc);
    entry.held = kept_held_image(version);
  }
  if (entry.held) {
    std::lock_guard<std::mutex> lock(versions_mutex_);
    for (size_t id = 0; id < entries_.size(); ++id) {
      if (entries_[id].held == entry.held && versions_[id] == version) return int32_t(id);  // shared, as the table shares
    }
  } else {
    open_table();
    std::string error;
    entry.table_id = api_->add_image(table_, desc, &error);
    if (!error.empty()) throw InputError("image '" + desc.name + "': " + error);
    if (entry.table_id < 0) return entry.table_id;
    for (size_t id = 0; id < entries_.size(); ++id) {
      if (!entries_[id].held && entries_[id].table_id == entry.table_id) return int32_t(id);
    }
  }
  std::lock_guard<std::mutex> lock(versions_mutex_);
  entries_.push_back(std::move(entry));
  descs_.push_back(desc);
  versions_.push_back(version);
  return int32_t(entries_.size() - 1);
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
  if (version.empty()) version = version_of(descs_[size_t(id)]);
  return version;
}

std::string Images::version_of(const ImageDesc& d) const {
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
  return std::to_string(h.value());
}

void Images::lookup_general(int32_t id, const TextureLookup& at, float rgba[4]) const {
  if (id < 0 || size_t(id) >= entries_.size()) {
    std::copy_n(kMissing, 4, rgba);
    return;
  }
  const Entry& e = entries_[size_t(id)];
  if (e.held) lookup_held(*e.held, at, rgba);
  else api_->lookup(table_, e.table_id, at, rgba);
}

void Images::set_max_memory_mb(float mb) {
  max_memory_mb_ = mb;
  if (table_ != nullptr) api_->set_max_memory_mb(table_, mb);
  refresh_kinds();
}

void Images::refresh_kinds() {
  for (Entry& e : entries_) {
    e.kinds = ImageKindLookups();
    if (!e.held && table_ != nullptr) api_->kind_lookups_of(table_, e.table_id, e.kinds);
  }
}

int64_t Images::cache_memory_bytes() const {
  int64_t bytes = table_ != nullptr ? api_->cache_memory_bytes(table_) : 0;
  for (const Entry& e : entries_) bytes += e.held ? e.held->bytes() : 0;  // as the table counts its held levels
  return bytes;
}

std::vector<std::string> Images::warnings() const { return table_ != nullptr ? api_->warnings(table_) : std::vector<std::string>{}; }

std::shared_ptr<const HeldImage> Images::held_image(int32_t id) const {
  if (id < 0 || size_t(id) >= entries_.size()) return nullptr;
  const Entry& e = entries_[size_t(id)];
  return e.held ? e.held : api_->held_image(table_, e.table_id);
}

}  // namespace morpho
