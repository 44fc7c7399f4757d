#include "shading/held_image.h"

#include <cmath>
#include <map>
#include <mutex>

#include "shading/resident_lookup.h"

namespace morpho {

int64_t HeldImage::bytes() const {
  int64_t total = 0;
  for (const Level& l : levels) total += int64_t(l.width) * l.height * meaning.channels * (levels_u8 ? 1 : 4);
  return total;
}

void lookup_held(const HeldImage& image, const TextureLookup& at, float rgba[4]) {
  using namespace resident_lookup;
  // ImageTable::lookup and lookup_tile with read_resident's held branch (OIIO's t = 0 is the top row).
  float s = at.u, t = 1.0f - at.v;
  const float rnd = image_lookup::stochastic_mip_choice(s, t);
  float texel[4] = {0, 0, 0, 0};
  // The table hands coordinates it cannot index (not finite, beyond 1e5) to OIIO; a world's
  // (u, v) are in [0, 1]. Here a non-finite one reads as 0 (as a non-finite texel does) and a
  // far one is wrapped first, which only Repeat reads the same way (Extend and Clip read an edge).
  if (!(std::isfinite(s) && std::isfinite(t))) {
    std::fill_n(rgba, 4, 0.0f);
    return;
  }
  const float far_s = std::abs(s) > 1e5f ? s - std::floor(s) : s, far_t = std::abs(t) > 1e5f ? t - std::floor(t) : t;
  OiioProbes probes;
  oiio_probes_of(image.levels, at, rnd, probes);
  const int channels = image.meaning.channels;
  const HeldImage::Level& l = image.levels[size_t(probes.level)];
  add_probes(probes, far_s, far_t, channels, [&](float si, float ti, float value[4]) {
    read_held_level(l.texels_u8, l.texels_f32, image.levels_u8, l.width, l.height, channels, si, ti, at, value);
    return true;
  }, texel);
  image_lookup::rgba_from_texel(texel, image.meaning, s, t, at, rgba);
}

namespace {

struct KeptHeldImages {
  std::mutex mutex;
  std::map<std::string, std::shared_ptr<const HeldImage>> images;
};

KeptHeldImages& kept_held_images() {
  static KeptHeldImages* kept = new KeptHeldImages;  // never destroyed: scenes may outlive statics at exit
  return *kept;
}

}  // namespace

void keep_held_image(const std::string& version, std::shared_ptr<const HeldImage> image) {
  KeptHeldImages& kept = kept_held_images();
  std::lock_guard<std::mutex> lock(kept.mutex);
  kept.images[version] = std::move(image);
}

std::shared_ptr<const HeldImage> kept_held_image(const std::string& version) {
  KeptHeldImages& kept = kept_held_images();
  std::lock_guard<std::mutex> lock(kept.mutex);
  const auto it = kept.images.find(version);
  return it == kept.images.end() ? nullptr : it->second;
}

bool held_images_kept() {
  KeptHeldImages& kept = kept_held_images();
  std::lock_guard<std::mutex> lock(kept.mutex);
  return !kept.images.empty();
}

}  // namespace morpho
