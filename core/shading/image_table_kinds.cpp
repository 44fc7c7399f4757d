// ImageTable's lookups specialised per held image kind (shading/held_lookup_kind.h): each kind's
// function, the table of them chosen for an image, and the path of a kind lookup whose level is
// not held.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <type_traits>

#include "shading/held_lookup_kind.h"
#include "shading/image_lookup_finish.h"
#include "shading/image_table.h"
#include "shading/image_table_image.h"
#include "shading/resident_lookup.h"

namespace morpho {

// A kind lookup whose level is not held: lookup_tile's steps after the probes, out of line (so
// that each kind's function stays its held path).
template <class Probes>
[[gnu::noinline]] void ImageTable::lookup_not_held(const Image& image, const Probes& probes, float s, float t, const TextureLookup& at,
                                                   float rnd, float rgba[4]) const {
  float texel[4] = {0, 0, 0, 0};
  if (!read_probes(image, probes, s, t, at, texel) && !lookup_oiio(image, 0, s, t, at, rnd, texel)) {
    std::copy_n(image_table_detail::kMissing, 4, rgba);
    return;
  }
  image_lookup::rgba_from_texel(texel, {image.channels[0], image.colorspace, image.alpha, image.associated}, s, t, at, rgba);
}

// The general path's steps for a held non-UDIM image of one kind, with the tests of other kinds
// left out (shading/held_lookup_kind.h): the coordinate check, the probes, one level's reads, the
// decode. A level not held (read tile by tile, or by OIIO) and coordinates the held reads cannot
// index take the general path's own steps.
template <class T, int kChannels, bool kSrgb, TextureInterpolation kInterp, TextureExtension kExt>
void ImageTable::lookup_of_kind(const ImageTable& table, const Image& image, float s, float t, const TextureLookup& at,
                                float rgba[4]) {
  using namespace resident_lookup;
  if (!(std::isfinite(s) && std::isfinite(t)) || std::abs(s) > 1e5f || std::abs(t) > 1e5f) [[unlikely]] {
    table.lookup_tile(image, 0, s, t, at, rgba);
    return;
  }
  const float rnd = image_lookup::stochastic_mip_choice(s, t);
  OiioProbes probes;
  oiio_probes_of(image.levels, at, rnd, probes);
  float texel[4] = {0, 0, 0, 0};
  const image_lookup::TexelMeaning meaning{kChannels, image.colorspace, image.alpha, image.associated};
  if (probes.level < image.first_resident) [[unlikely]] {
    table.lookup_not_held(image, probes, s, t, at, rnd, rgba);
    return;
  }
  const Image::Level& l = image.levels[size_t(probes.level)];
  const T* texels;
  if constexpr (std::is_same_v<T, uint8_t>) texels = l.texels_u8.data();
  else texels = l.texels_f32.data();
  if (probes.count == 1) [[likely]] {
    // add_probes' one-probe sum, with the read inlined here: through add_probes' lambda, called
    // from its two paths, GCC kept the read out of line (a call and the spills of its arguments).
    float value[4] = {0, 0, 0, 0};
    read_kind<T, kChannels, kInterp, kExt>(texels, l.width, l.height, s, t, value);
    for (int c = 0; c < kChannels; ++c) texel[c] += value[c];
  } else {
    add_probes(probes, s, t, kChannels, [&](float si, float ti, float value[4]) {
      read_kind<T, kChannels, kInterp, kExt>(texels, l.width, l.height, si, ti, value);
      return true;
    }, texel);
  }
  rgba_of_kind<std::is_same_v<T, uint8_t>, kChannels, kSrgb>(texel, meaning, at, rgba);
}

template <class T, int kChannels, bool kSrgb>
void ImageTable::choose_kind_lookups_of(Image& image) {
  using I = TextureInterpolation;
  using E = TextureExtension;
  static_assert(int(I::Linear) == 0 && int(I::Closest) == 1 && int(I::Cubic) == 2);
  static_assert(int(E::Repeat) == 0 && int(E::Extend) == 1);
  image.kind[size_t(I::Linear)][0] = &lookup_of_kind<T, kChannels, kSrgb, I::Linear, E::Repeat>;
  image.kind[size_t(I::Linear)][1] = &lookup_of_kind<T, kChannels, kSrgb, I::Linear, E::Extend>;
  image.kind[size_t(I::Closest)][0] = &lookup_of_kind<T, kChannels, kSrgb, I::Closest, E::Repeat>;
  image.kind[size_t(I::Closest)][1] = &lookup_of_kind<T, kChannels, kSrgb, I::Closest, E::Extend>;
  image.kind[size_t(I::Cubic)][0] = &lookup_of_kind<T, kChannels, kSrgb, I::Cubic, E::Repeat>;
  image.kind[size_t(I::Cubic)][1] = &lookup_of_kind<T, kChannels, kSrgb, I::Cubic, E::Extend>;
}

void ImageTable::choose_kind_lookups(Image& image) const {
  // Clip (index 2) always takes the general path (its transparent outside and black texels).
  for (auto& row : image.kind) std::fill(std::begin(row), std::end(row), nullptr);
  const int channels = image.channels.empty() ? 0 : image.channels[0];
  const bool srgb = image.colorspace == ImageColorSpace::Srgb;
  const bool plain = image.colorspace == ImageColorSpace::Linear || image.colorspace == ImageColorSpace::NonColor;
  if (!kind_lookups_ || !image.resident() || !image.tiles.empty() || image.handles.size() != 1 || image.handles[0] == nullptr ||
      image.levels.empty() || !(channels == 3 || channels == 4) || !(srgb || plain)) {
    return;
  }
  if (image.levels_u8) {
    if (channels == 3) srgb ? choose_kind_lookups_of<uint8_t, 3, true>(image) : choose_kind_lookups_of<uint8_t, 3, false>(image);
    else srgb ? choose_kind_lookups_of<uint8_t, 4, true>(image) : choose_kind_lookups_of<uint8_t, 4, false>(image);
  } else {
    if (channels == 3) srgb ? choose_kind_lookups_of<float, 3, true>(image) : choose_kind_lookups_of<float, 3, false>(image);
    else srgb ? choose_kind_lookups_of<float, 4, true>(image) : choose_kind_lookups_of<float, 4, false>(image);
  }
}

void ImageTable::kind_lookups_of(int32_t id, ImageKindLookups& out) const {
  out = ImageKindLookups();
  if (id < 0 || size_t(id) >= images_.size()) return;
  const Image& image = *images_[size_t(id)];
  for (int i = 0; i < 3; ++i) std::copy_n(image.kind[i], 3, out.kind[i]);
  out.image = &image;
}

bool ImageTable::kind_lookups(int32_t id) const {
  return id >= 0 && size_t(id) < images_.size() && images_[size_t(id)]->kind[0][0] != nullptr;
}

}  // namespace morpho
