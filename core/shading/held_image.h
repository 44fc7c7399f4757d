// An image whose every MIP level the OIIO plugin's ImageTable holds in memory (shading/image_table.h:
// an HDR world of 1024 x 512 float RGBA with its levels is 10.7 MiB, well inside a quarter of the
// default limit), given to the core as those levels: its lookups are the table's direct reads of
// held levels (shading/resident_lookup.h, shading/image_lookup_finish.h), the same arithmetic
// compiled into the core, so they give the table's bits without OpenImageIO.
//
// A farm's export asks the table for the levels of a scene whose images are all held
// (Images::held_image) and writes them into the frame's export; each tile maps them read-only and
// keeps them (keep_held_image, by Images::version of the image), so a tile under an HDR world
// never loads the plugin and its ~250 libraries (0.44 CPU s per tile, docs/FARM.md).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "shading/image_lookup_finish.h"

namespace morpho {

struct HeldImage {
  struct Level {
    int width = 0, height = 0;
    const float* texels_f32 = nullptr;  // rows top-down (OIIO's), `channels` per texel
    const uint8_t* texels_u8 = nullptr;  // 8-bit files: as stored
  };
  std::vector<Level> levels;  // every MIP level, finest first
  bool levels_u8 = false;
  image_lookup::TexelMeaning meaning;
  std::shared_ptr<const void> owner;  // keeps the texels alive
  int64_t bytes() const;
};

// What ImageTable::lookup gives for a non-UDIM image every level of which it holds (first
// resident level 0), given those levels.
void lookup_held(const HeldImage& image, const TextureLookup& at, float rgba[4]);

// Keeps `image` for the images whose Images::version is `version` (a farm tile, from its frame's
// export): a scene that adds such an image reads it instead of opening it through OIIO.
void keep_held_image(const std::string& version, std::shared_ptr<const HeldImage> image);
// The kept image for `version`, or null; held_images_kept: whether any is (else no version need be computed).
std::shared_ptr<const HeldImage> kept_held_image(const std::string& version);
bool held_images_kept();

}  // namespace morpho
