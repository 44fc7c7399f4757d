// A held image (shading/held_image.h) gives the image table's bits: the levels the table holds,
// copied out as a farm's export copies them, read by the core's own lookup_held at random points,
// footprints, interpolations, extensions and texel meanings, against ImageTable::lookup.
#include "shading/held_image.h"

#include <gtest/gtest.h>

#include <OpenImageIO/imageio.h>

#include <cstring>
#include <filesystem>
#include <random>

#include <unistd.h>

#include "shading/image_table.h"

namespace morpho {
namespace {

namespace fs = std::filesystem;

template <class T>
std::string write_image(const std::string& name, int width, int height, int channels, std::mt19937& rng) {
  const fs::path dir = fs::temp_directory_path() / ("morpho_held_image_test_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string path = (dir / name).string();
  std::vector<T> pixels(size_t(width) * height * channels);
  std::uniform_real_distribution<float> value(0.0f, 4.0f);  // HDR values, alpha beyond 1 too
  for (T& p : pixels) p = std::is_same_v<T, float> ? T(value(rng)) : T(rng() & 255u);
  auto out = OIIO::ImageOutput::create(path);
  OIIO::ImageSpec spec(width, height, channels, std::is_same_v<T, float> ? OIIO::TypeDesc::FLOAT : OIIO::TypeDesc::UINT8);
  if (channels == 4 || channels == 2) spec.alpha_channel = channels - 1;
  spec.attribute("oiio:UnassociatedAlpha", 1);
  EXPECT_TRUE(out && out->open(path, spec));
  EXPECT_TRUE(out->write_image(spec.format, pixels.data()));
  out->close();
  return path;
}

void expect_held_lookups_are_the_tables(const std::string& path, ImageColorSpace cs, ImageAlpha alpha, std::mt19937& rng) {
  ImageTable table;
  ImageDesc desc;
  desc.name = fs::path(path).filename().string();
  desc.path = path;
  desc.colorspace = cs;
  desc.alpha = alpha;
  const int32_t id = table.add(desc);
  table.set_max_memory_mb(1024.0f);  // a render's limit: every level held
  ASSERT_EQ(table.first_resident_level(id), 0);
  const std::shared_ptr<const HeldImage> held = table.held_image(id);
  ASSERT_TRUE(held != nullptr);
  EXPECT_GT(held->levels.size(), 5u);
  std::uniform_real_distribution<float> uv(-1.5f, 2.5f), scale(-12.0f, 0.0f), unit(-1.0f, 1.0f);
  int differing = 0;
  for (int i = 0; i < 20000; ++i) {
    TextureLookup at;
    at.u = uv(rng), at.v = uv(rng);
    // Footprints from a fraction of a texel to the whole image, stretched in any direction.
    const float size = std::exp2(scale(rng));
    at.dudx = unit(rng) * size, at.dvdx = unit(rng) * size, at.dudy = unit(rng) * size, at.dvdy = unit(rng) * size;
    if (i % 7 == 0) at.dudx = at.dvdx = at.dudy = at.dvdy = 0.0f;  // an Environment Texture's lookup
    at.interpolation = TextureInterpolation(i % 3);
    at.extension = TextureExtension((i / 3) % 3);
    at.unassociate_alpha = (i / 9) % 2 == 1;
    float a[4], b[4];
    table.lookup(id, at, a);
    lookup_held(*held, at, b);
    differing += std::memcmp(a, b, sizeof a) != 0;
  }
  EXPECT_EQ(differing, 0) << path;
  // The copy outlives the table that made it.
  const std::shared_ptr<const HeldImage> copy = table.held_image(id);
  float before[4], after[4];
  TextureLookup at;
  at.u = 0.3f, at.v = 0.6f;
  lookup_held(*copy, at, before);
  table.set_max_memory_mb(0.001f);  // nothing held: the table's levels are released
  EXPECT_TRUE(table.held_image(id) == nullptr);
  lookup_held(*copy, at, after);
  EXPECT_EQ(std::memcmp(before, after, sizeof before), 0);
}

TEST(HeldImage, LookupsOfTheTablesHeldLevelsGiveTheTablesBits) {
  std::mt19937 rng(11);
  // An HDR world's layout (float RGBA, 2:1), a straight-alpha float image, 8-bit sRGB RGB and grey + alpha.
  expect_held_lookups_are_the_tables(write_image<float>("world.exr", 256, 128, 4, rng), ImageColorSpace::Linear,
                                     ImageAlpha::Straight, rng);
  expect_held_lookups_are_the_tables(write_image<float>("rgb.exr", 200, 120, 3, rng), ImageColorSpace::Linear,
                                     ImageAlpha::None, rng);
  expect_held_lookups_are_the_tables(write_image<uint8_t>("srgb.png", 96, 160, 3, rng), ImageColorSpace::Srgb,
                                     ImageAlpha::Straight, rng);
  expect_held_lookups_are_the_tables(write_image<uint8_t>("grey.png", 64, 64, 2, rng), ImageColorSpace::FilmicLog,
                                     ImageAlpha::Premultiplied, rng);
}

TEST(HeldImage, KeptImagesAreFoundByTheirVersion) {
  auto image = std::make_shared<HeldImage>();
  keep_held_image("held-image-test-version", image);
  EXPECT_TRUE(held_images_kept());
  EXPECT_EQ(kept_held_image("held-image-test-version"), image);
  EXPECT_TRUE(kept_held_image("another version") == nullptr);
}

}  // namespace
}  // namespace morpho
