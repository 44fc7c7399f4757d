// The image table against small synthetic images written by OpenImageIO: texel values at texel
// centres, bilinear midpoints, wrap modes, sRGB decoding, alpha association, channel layouts,
// NaN texels, missing files and the texture cache's memory bound.
#include "shading/image_table.h"

#include <gtest/gtest.h>

#include <OpenImageIO/imageio.h>

#include <cmath>
#include <filesystem>
#include <cstring>
#include <fstream>
#include <thread>
#include <tuple>

#include <unistd.h>

#include "shading/color_util.h"
#include "shading/image_lookup_finish.h"
#include "shading/images.h"

namespace morpho {
namespace {

namespace fs = std::filesystem;

fs::path temp_dir() {
  const fs::path dir = fs::temp_directory_path() / ("morpho_image_table_test_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir;
}

// Writes an image; `pixels` rows from the top (OIIO's order), `channels` per pixel.
template <class T>
std::string write(const std::string& name, int width, int height, int channels, const std::vector<T>& pixels) {
  const std::string path = (temp_dir() / name).string();
  auto out = OIIO::ImageOutput::create(path);
  OIIO::ImageSpec spec(width, height, channels, std::is_same_v<T, float> ? OIIO::TypeDesc::FLOAT : OIIO::TypeDesc::UINT8);
  if (channels == 4 || channels == 2) spec.alpha_channel = channels - 1;
  spec.attribute("oiio:UnassociatedAlpha", 1);  // the values are stored as given (PNG: straight)
  EXPECT_TRUE(out && out->open(path, spec));
  EXPECT_TRUE(out->write_image(spec.format, pixels.data()));
  out->close();
  return path;
}

// Texel centre (i, j) from the top in Blender's (u, v), v up.
TextureLookup at_texel(int i, int j, int width, int height) {
  TextureLookup at;
  at.u = (float(i) + 0.5f) / float(width);
  at.v = 1.0f - (float(j) + 0.5f) / float(height);
  return at;
}

ImageDesc file(const std::string& path, ImageColorSpace cs = ImageColorSpace::Linear, ImageAlpha alpha = ImageAlpha::Straight) {
  ImageDesc d;
  d.name = fs::path(path).filename().string();
  d.path = path;
  d.colorspace = cs;
  d.alpha = alpha;
  return d;
}

// A float pixel array (a packed or generated image), linear, rows bottom-up as Blender's.
ImageDesc pixel_array(const std::string& name, std::vector<float> values, int width, int height, int channels) {
  auto pixels = std::make_shared<std::vector<float>>(std::move(values));
  ImageDesc d;
  d.name = name;
  d.pixels = pixels;
  d.pixels_f32 = pixels->data();
  d.width = width, d.height = height, d.channels = channels;
  d.colorspace = ImageColorSpace::Linear;
  return d;
}

TEST(ImageTable, TexelCentresBilinearMidpointsAndWrapModes) {
  // 4 x 2 RGB float: red ramps along x, green is the row.
  std::vector<float> pixels;
  for (int j = 0; j < 2; ++j)
    for (int i = 0; i < 4; ++i) pixels.insert(pixels.end(), {float(i), float(j), 0.5f});
  ImageTable table;
  const int32_t id = table.add(file(write("ramp.exr", 4, 2, 3, pixels)));
  float rgba[4];
  for (int j = 0; j < 2; ++j) {
    for (int i = 0; i < 4; ++i) {
      table.lookup(id, at_texel(i, j, 4, 2), rgba);
      EXPECT_NEAR(rgba[0], float(i), 1e-5f);
      EXPECT_NEAR(rgba[1], float(j), 1e-5f);
      EXPECT_FLOAT_EQ(rgba[3], 1.0f);  // RGB: opaque
    }
  }
  TextureLookup mid = at_texel(1, 0, 4, 2);
  mid.u += 0.125f;  // half a texel to the right: the bilinear midpoint
  table.lookup(id, mid, rgba);
  EXPECT_NEAR(rgba[0], 1.5f, 1e-5f);
  TextureLookup beyond = at_texel(1, 0, 4, 2);
  beyond.u += 1.0f;  // Repeat
  table.lookup(id, beyond, rgba);
  EXPECT_NEAR(rgba[0], 1.0f, 1e-5f);
  beyond.extension = TextureExtension::Extend;
  beyond.u = 3.0f;
  table.lookup(id, beyond, rgba);
  EXPECT_NEAR(rgba[0], 3.0f, 1e-5f);  // the last column
  beyond.extension = TextureExtension::Clip;
  table.lookup(id, beyond, rgba);
  EXPECT_EQ(rgba[0] + rgba[1] + rgba[2] + rgba[3], 0.0f);
  TextureLookup closest = mid;
  closest.interpolation = TextureInterpolation::Closest;
  closest.u -= 0.01f;
  table.lookup(id, closest, rgba);
  EXPECT_NEAR(rgba[0], 1.0f, 1e-5f);
}

TEST(ImageTable, SrgbDecodeAfterTheLookupIsThePowerCurveWithinFloatRounding) {
  // A float sRGB image sweeping -0.1 .. 1.3 densely (the linear toe, the power segment, HDR
  // values above 1), read texel by texel: each decoded value is srgb_to_linear's (powf) within
  // 3e-7 relative + 3e-8 (powf's own float base rounds by ~1e-7, times 2.4; the lookup's
  // interpolated table is within 2.3e-8 of the exact curve; a 256-interval one misses by 6e-6).
  constexpr int kWidth = 4096;
  std::vector<float> pixels(size_t(kWidth) * 3);
  for (int i = 0; i < kWidth; ++i) {
    for (int c = 0; c < 3; ++c) pixels[size_t(i) * 3 + size_t(c)] = -0.1f + 1.4f * (float(i) + 0.31f * float(c)) / float(kWidth);
  }
  ImageTable table;
  const int32_t id = table.add(file(write("srgb_sweep.exr", kWidth, 1, 3, pixels), ImageColorSpace::Srgb));
  double worst = 0.0;
  for (int i = 0; i < kWidth; ++i) {
    TextureLookup at = at_texel(i, 0, kWidth, 1);
    at.interpolation = TextureInterpolation::Closest;
    float rgba[4];
    table.lookup(id, at, rgba);
    for (int c = 0; c < 3; ++c) {
      const float expected = svm::srgb_to_linear(pixels[size_t(i) * 3 + size_t(c)]);
      worst = std::max(worst, double(std::abs(rgba[c] - expected)));
      ASSERT_NEAR(rgba[c], expected, 3e-7f * std::abs(expected) + 3e-8f) << "texel " << i << " channel " << c << " value " << pixels[size_t(i) * 3 + size_t(c)];
    }
  }
  EXPECT_GT(worst, 0.0);  // the sweep reaches the interpolated segment (not only exact nodes)
  EXPECT_TRUE(table.warnings().empty());
}

TEST(ImageTable, SrgbDecodeOfThreeChannelsIsTheInterpolatedTablesBitForBit) {
  // The decode as it was made per channel (4097 node values, the index clamped to the last
  // interval, the step subtracted at each call) against decode_rgb (one range test for three
  // channels, the steps kept, c = 1 on an extra node): every float of the power segment
  // [0.04045, 1], and triples with a channel outside it (the toe, above 1, negative, NaN), which
  // take srgb_to_linear: the same bits.
  using image_lookup::SrgbDecode;
  constexpr int n = SrgbDecode::kIntervals;
  std::vector<float> power(n + 1);
  for (int i = 0; i <= n; ++i) power[size_t(i)] = float(std::pow((double(i) / n + 0.055) / 1.055, 2.4));
  auto reference = [&](float c) {
    if (!(c >= 0.04045f && c <= 1.0f)) return svm::srgb_to_linear(c);
    const float x = c * float(n);
    const int i = std::min(int(x), n - 1);
    const float f = x - float(i);
    return power[size_t(i)] + f * (power[size_t(i) + 1] - power[size_t(i)]);
  };
  auto bits = [](float v) {
    uint32_t b;
    std::memcpy(&b, &v, sizeof b);
    return b;
  };
  const SrgbDecode& decode = SrgbDecode::get();
  int64_t differ = 0, count = 0;
  for (uint32_t b = bits(0.04045f); b <= bits(1.0f); b += 3) {
    float rgb[3];
    for (uint32_t c = 0; c < 3; ++c) {
      const uint32_t bc = std::min(b + c, bits(1.0f));
      std::memcpy(&rgb[c], &bc, sizeof bc);
    }
    float expected[3] = {reference(rgb[0]), reference(rgb[1]), reference(rgb[2])};
    decode.decode_rgb(rgb);
    for (int c = 0; c < 3; ++c) differ += bits(rgb[c]) != bits(expected[c]), ++count;
  }
  const float outside[] = {-0.5f, -0.0f, 0.0f, 0.01f, 0.04045f, 0.0404499f, 1.0f, 1.0000001f, 1.7f, std::nanf("")};
  for (float a : outside) {
    for (float b : outside) {
      float rgb[3] = {a, b, 0.5f};
      const float expected[3] = {reference(a), reference(b), reference(0.5f)};
      decode.decode_rgb(rgb);
      for (int c = 0; c < 3; ++c) differ += bits(rgb[c]) != bits(expected[c]) && !(std::isnan(rgb[c]) && std::isnan(expected[c])), ++count;
    }
  }
  EXPECT_GT(count, 38000000);
  EXPECT_EQ(differ, 0);
}

TEST(ImageTable, SrgbIsDecodedAfterTheLookupAndAlphaIsAssociated) {
  // 2 x 1 RGBA 8-bit: straight alpha as PNG stores it.
  const std::vector<uint8_t> pixels = {200, 100, 50, 128, 10, 20, 30, 255};
  const std::string path = write("straight.png", 2, 1, 4, pixels);
  ImageTable table;
  const int32_t srgb = table.add(file(path, ImageColorSpace::Srgb));
  // OIIO caches a file once: a second use with other alpha handling needs its own file.
  const int32_t data = table.add(file(write("straight_data.png", 2, 1, 4, pixels), ImageColorSpace::NonColor));
  float rgba[4];
  table.lookup(srgb, at_texel(0, 0, 2, 1), rgba);
  const float a = 128.0f / 255.0f;
  // Premultiplied in 8 bits when read (as Cycles associates byte images), then decoded.
  EXPECT_NEAR(rgba[3], a, 1e-6f);
  EXPECT_NEAR(rgba[0], svm::srgb_to_linear(std::round(200.0f * a) / 255.0f), 2.5e-3f);
  TextureLookup straight = at_texel(0, 0, 2, 1);
  straight.unassociate_alpha = true;  // the Alpha output is used: Color is straight again
  table.lookup(srgb, straight, rgba);
  EXPECT_NEAR(rgba[0], svm::srgb_to_linear(200.0f / 255.0f), 6e-3f);  // 8-bit premultiplied, as in Cycles
  table.lookup(data, at_texel(0, 0, 2, 1), rgba);  // Non-Color: neither decoded nor associated
  EXPECT_NEAR(rgba[0], 200.0f / 255.0f, 1e-6f);
  EXPECT_NEAR(rgba[3], a, 1e-6f);
  EXPECT_TRUE(table.warnings().empty());
  (void)table.add(file(path, ImageColorSpace::NonColor));
  ASSERT_EQ(table.warnings().size(), 1u);
  EXPECT_NE(table.warnings()[0].find("other alpha"), std::string::npos) << table.warnings()[0];
}

TEST(ImageTable, ChannelLayoutsNaNTexelsAndPixelArrays) {
  ImageTable table;
  float rgba[4];
  const int32_t grey = table.add(file(write("grey.exr", 1, 1, 1, std::vector<float>{0.25f})));
  table.lookup(grey, at_texel(0, 0, 1, 1), rgba);
  EXPECT_FLOAT_EQ(rgba[0], 0.25f);
  EXPECT_FLOAT_EQ(rgba[2], 0.25f);
  EXPECT_FLOAT_EQ(rgba[3], 1.0f);
  const int32_t grey_alpha = table.add(file(write("ga.exr", 1, 1, 2, std::vector<float>{0.3f, 0.6f})));
  table.lookup(grey_alpha, at_texel(0, 0, 1, 1), rgba);
  EXPECT_FLOAT_EQ(rgba[1], 0.3f);
  EXPECT_FLOAT_EQ(rgba[3], 0.6f);
  const int32_t nan = table.add(file(write("nan.exr", 1, 1, 3, std::vector<float>{std::nanf(""), 1.0f, 1.0f})));
  table.lookup(nan, at_texel(0, 0, 1, 1), rgba);
  EXPECT_EQ(rgba[0] + rgba[1] + rgba[2], 0.0f);

  // Pixel arrays (packed / generated images): rows bottom-up, as Blender stores them.
  const int32_t id = table.add(pixel_array("generated", {0.1f, 0.2f, 0.3f, 1.0f, 0.7f, 0.8f, 0.9f, 1.0f}, 1, 2, 4));
  TextureLookup bottom;
  bottom.u = 0.5f, bottom.v = 0.25f;
  table.lookup(id, bottom, rgba);
  EXPECT_NEAR(rgba[0], 0.1f, 1e-6f);
  bottom.v = 0.75f;
  table.lookup(id, bottom, rgba);
  EXPECT_NEAR(rgba[2], 0.9f, 1e-6f);
  EXPECT_TRUE(table.warnings().empty());
}

TEST(ImageTable, NonFiniteTexelsWarnOnceNamingTheImage) {
  // A pixel array at add(); a float file when its level 0 is first held in memory (not before,
  // not again); lookups still read such texels as 0.
  ImageTable table;
  (void)table.add(pixel_array("bad pixels", {0.5f, std::nanf(""), 0.5f, 0.5f, 0.5f, 0.5f, INFINITY, 0.5f, 0.5f, 0.5f, 0.5f, 0.5f},
                               2, 2, 3));
  ASSERT_EQ(table.warnings().size(), 1u);
  EXPECT_NE(table.warnings()[0].find("'bad pixels' has 2 texels with NaN"), std::string::npos) << table.warnings()[0];
  const int32_t file_id = table.add(file(write("bad_texel.exr", 2, 1, 3, std::vector<float>{1, 1, 1, 1, -INFINITY, 1})));
  const int32_t good = table.add(file(write("good_texels.exr", 2, 1, 3, std::vector<float>{1, 1, 1, 1, 1, 1})));
  EXPECT_EQ(table.warnings().size(), 1u);
  table.set_max_memory_mb(1024.0f);
  table.set_max_memory_mb(0.001f);
  table.set_max_memory_mb(1024.0f);
  ASSERT_TRUE(table.resident(file_id) && table.resident(good));
  const auto warnings = table.warnings();
  ASSERT_EQ(warnings.size(), 2u);
  EXPECT_NE(warnings[1].find("'bad_texel.exr' has 1 texel with NaN"), std::string::npos) << warnings[1];
  float rgba[4];
  table.lookup(file_id, at_texel(1, 0, 2, 1), rgba);
  EXPECT_EQ(rgba[0] + rgba[1] + rgba[2], 0.0f);
}

TEST(ImageTable, MissingCorruptAndEmptyImagesAreMagentaWithAWarning) {
  ImageTable table;
  const std::string corrupt = (temp_dir() / "corrupt.png").string();
  { std::ofstream(corrupt) << "not a png"; }
  const std::string empty = (temp_dir() / "empty.exr").string();
  { std::ofstream touch(empty); }  // a 0-byte file (`std::ofstream(empty);` would declare a stream named empty)
  float rgba[4];
  for (const std::string& path : {(temp_dir() / "absent.png").string(), corrupt, empty}) {
    const int32_t id = table.add(file(path));
    table.lookup(id, TextureLookup{}, rgba);
    EXPECT_FLOAT_EQ(rgba[0], 1.0f);
    EXPECT_FLOAT_EQ(rgba[1], 0.0f);
    EXPECT_FLOAT_EQ(rgba[2], 1.0f);
  }
  const auto warnings = table.warnings();
  ASSERT_EQ(warnings.size(), 3u);
  EXPECT_NE(warnings[0].find("absent.png"), std::string::npos) << warnings[0];
  EXPECT_NE(warnings[1].find("corrupt.png"), std::string::npos);
}

TEST(ImageTable, UdimTilesAndCoordinatesOutsideThem) {
  const std::string dir = temp_dir().string();
  write("tex.1001.exr", 1, 1, 3, std::vector<float>{1.0f, 0.0f, 0.0f});
  write("tex.1002.exr", 1, 1, 3, std::vector<float>{0.0f, 1.0f, 0.0f});
  ImageDesc d = file(dir + "/tex.<UDIM>.exr");
  d.tiles = {1001, 1002};
  ImageTable table;
  const int32_t id = table.add(d);
  float rgba[4];
  TextureLookup at;
  at.u = 1.5f, at.v = 0.5f;
  table.lookup(id, at, rgba);
  EXPECT_FLOAT_EQ(rgba[1], 1.0f);
  at.u = 2.5f;  // tile 1003 does not exist: Cycles' magenta
  table.lookup(id, at, rgba);
  EXPECT_FLOAT_EQ(rgba[0], 1.0f);
  EXPECT_FLOAT_EQ(rgba[2], 1.0f);
}

TEST(ImageTable, AFootprintBetweenTwoMipLevelsReadsOneOfThemWithItsTrilinearWeight) {
  // A 64 x 64 checker of single texels (0, 1): MIP level 1 (2 x 2 box) is 0.5 everywhere. A
  // footprint of 1.5 texels lies between levels 0 and 1: each lookup returns level 0's texel or
  // level 1's 0.5, never a blend (stochastic MIP selection), and both levels are chosen.
  const int size = 64;
  std::vector<float> pixels(size_t(size) * size);
  for (int j = 0; j < size; ++j)
    for (int i = 0; i < size; ++i) pixels[size_t(j) * size + size_t(i)] = float((i + j) % 2);
  ImageTable table;
  const int32_t id = table.add(file(write("texel_checker.exr", size, size, 1, pixels)));
  int level0 = 0, level1 = 0, blended = 0;
  float rgba[4];
  for (int j = 0; j < size; ++j) {
    for (int i = 0; i < size; ++i) {
      TextureLookup at = at_texel(i, j, size, size);
      at.dudx = at.dvdy = 1.5f / float(size);
      table.lookup(id, at, rgba);
      if (std::abs(rgba[0] - float((i + j) % 2)) < 1e-4f) ++level0;
      else if (std::abs(rgba[0] - 0.5f) < 1e-4f) ++level1;
      else ++blended;
    }
  }
  EXPECT_EQ(blended, 0);
  EXPECT_GT(level0, size * size / 10);
  EXPECT_GT(level1, size * size / 10);
}

// Lookups of `id` in `direct` (its level 0 resident) against the same image read through OIIO's
// cache in `cached`, at random points in and around [0, 1]^2 with magnified footprints
// (isotropic and stretched, under a texel), every extension, Linear and Closest.
float largest_difference_from_oiio(const ImageTable& direct, const ImageTable& cached, int32_t id, int width, int height) {
  uint32_t state = 12345u;
  auto uniform = [&]() {
    state = state * 1664525u + 1013904223u;
    return float(state >> 8) * (1.0f / 16777216.0f);
  };
  float largest = 0.0f;
  for (int i = 0; i < 4000; ++i) {
    TextureLookup at;
    at.u = uniform() * 1.4f - 0.2f;
    at.v = uniform() * 1.4f - 0.2f;
    const float angle = uniform() * 6.2831853f, major = uniform() * 0.95f, minor = major * (0.1f + 0.9f * uniform());
    at.dudx = major * std::cos(angle) / float(width), at.dvdx = major * std::sin(angle) / float(height);
    at.dudy = -minor * std::sin(angle) / float(width), at.dvdy = minor * std::cos(angle) / float(height);
    at.extension = TextureExtension(i % 3);
    at.interpolation = (i / 3) % 4 == 0 ? TextureInterpolation::Closest : TextureInterpolation::Linear;
    if (at.interpolation == TextureInterpolation::Closest) {
      // Away from texel edges, where a rounding of s * width may pick either texel.
      const float fx = at.u * float(width) - std::floor(at.u * float(width));
      const float fy = (1.0f - at.v) * float(height) - std::floor((1.0f - at.v) * float(height));
      if (std::min({fx, fy, 1.0f - fx, 1.0f - fy}) < 1e-3f) continue;
    }
    float a[4], b[4];
    direct.lookup(id, at, a);
    cached.lookup(id, at, b);
    for (int c = 0; c < 4; ++c) largest = std::max(largest, std::abs(a[c] - b[c]) / std::max(1.0f, std::abs(b[c])));
  }
  return largest;
}

TEST(ImageTable, MagnifiedLookupsOfResidentImagesGiveOiiosValues) {
  // Float RGBA (an HDR world's EXR) and 8-bit RGBA with straight alpha (a PNG, associated when
  // read, sRGB-decoded after the lookup), both non-power-of-two wide.
  const int width = 96, height = 40;
  std::vector<float> hdr(size_t(width) * height * 4);
  std::vector<uint8_t> png(size_t(width) * height * 4);
  for (size_t i = 0; i < hdr.size(); ++i) {
    hdr[i] = float((i * 7919u) % 1000u) / 100.0f;
    png[i] = uint8_t((i * 104729u) % 251u);
  }
  const std::string hdr_path = write("resident.exr", width, height, 4, hdr);
  const std::string png_path = write("resident.png", width, height, 4, png);
  ImageTable direct, cached(0.001f);
  cached.set_oiio_only(true);
  for (const auto& [path, cs] : {std::pair{hdr_path, ImageColorSpace::Linear}, std::pair{png_path, ImageColorSpace::Srgb}}) {
    const int32_t a = direct.add(file(path, cs)), b = cached.add(file(path, cs));
    ASSERT_EQ(a, b);
    direct.set_max_memory_mb(1024.0f);  // a render sets the limit: the images are read into memory
    cached.set_max_memory_mb(0.001f);
    EXPECT_TRUE(direct.resident(a)) << path;
    EXPECT_FALSE(cached.resident(b)) << path;
    EXPECT_LT(largest_difference_from_oiio(direct, cached, a, width, height), 2e-6f) << path;
  }
  // The resident levels count against the limit; a lower limit gives them up.
  EXPECT_GE(direct.cache_memory_bytes(), int64_t(hdr.size() * 4 + png.size()));
  direct.set_max_memory_mb(0.001f);
  EXPECT_FALSE(direct.resident(0));
  EXPECT_LT(largest_difference_from_oiio(direct, cached, 0, width, height), 1e-7f);
}

// Lookups at every scale (footprints from 1/20 to 300 texels of level 0, stretched up to 4:1 at
// any angle) in `direct` (some or all of the image's MIP levels resident) against `cached` (none):
// the largest difference relative to max(1, |value|), and how many of the lookups were minified.
float largest_difference_at_every_scale(const ImageTable& direct, const ImageTable& cached, int32_t id, int width, int height,
                                        int& minified) {
  uint32_t state = 987654u;
  auto uniform = [&]() {
    state = state * 1664525u + 1013904223u;
    return float(state >> 8) * (1.0f / 16777216.0f);
  };
  float largest = 0.0f;
  minified = 0;
  for (int i = 0; i < 6000; ++i) {
    TextureLookup at;
    at.u = uniform() * 1.4f - 0.2f;
    at.v = uniform() * 1.4f - 0.2f;
    const float major = 0.05f * std::pow(6000.0f, uniform()), minor = major / (1.0f + 3.0f * uniform() * uniform());
    const float angle = uniform() * 6.2831853f;
    at.dudx = major * std::cos(angle) / float(width), at.dvdx = major * std::sin(angle) / float(height);
    at.dudy = -minor * std::sin(angle) / float(width), at.dvdy = minor * std::cos(angle) / float(height);
    at.extension = TextureExtension(i % 3);
    at.interpolation = TextureInterpolation((i / 3) % 3);
    if (at.interpolation == TextureInterpolation::Closest) {
      // Away from the texel edges of every level, where a rounding may pick either texel.
      bool near_edge = false;
      for (int w = width, h = height; !near_edge; w = std::max(1, w / 2), h = std::max(1, h / 2)) {
        const float fx = at.u * float(w) - std::floor(at.u * float(w));
        const float fy = (1.0f - at.v) * float(h) - std::floor((1.0f - at.v) * float(h));
        near_edge = std::min({fx, fy, 1.0f - fx, 1.0f - fy}) < 1e-3f;
        if (w == 1 && h == 1) break;
      }
      if (near_edge) continue;
    }
    minified += minor > 1.0f;
    float a[4], b[4];
    direct.lookup(id, at, a);
    cached.lookup(id, at, b);
    for (int c = 0; c < 4; ++c) largest = std::max(largest, std::abs(a[c] - b[c]) / std::max(1.0f, std::abs(b[c])));
  }
  return largest;
}

TEST(ImageTable, LookupsFromResidentMipLevelsGiveOiiosValuesAtEveryScale) {
  // Closest, Linear and Cubic lookups, every extension, magnified to minified past the coarsest
  // level, of: an 8-bit RGB PNG above the tiled-copy size (read from its tiled, MIP-mapped copy)
  // and a float RGBA EXR of odd sizes (OIIO's automip), each with all of its levels resident and
  // with only the coarse ones of the PNG.
  const int pw = 1100, ph = 1000, ew = 150, eh = 70;
  std::vector<uint8_t> png(size_t(pw) * ph * 4);
  for (size_t i = 0; i < png.size(); ++i) png[i] = uint8_t((i * 2654435761u >> 7) % 256u);
  std::vector<float> exr(size_t(ew) * eh * 4);
  for (size_t i = 0; i < exr.size(); ++i) exr[i] = float((i * 7919u) % 1000u) / 100.0f;
  const std::string png_path = write("pyramid.png", pw, ph, 4, png);
  const std::string exr_path = write("pyramid.exr", ew, eh, 4, exr);
  ImageTable cached(0.001f);
  cached.set_oiio_only(true);  // every lookup through OIIO's TextureSystem
  const int32_t cp = cached.add(file(png_path)), ce = cached.add(file(exr_path));
  cached.set_max_memory_mb(0.001f);
  ASSERT_FALSE(cached.resident(cp));
  ASSERT_FALSE(cached.resident(ce));
  ASSERT_EQ(cached.tiled_levels(cp), 0);
  for (const float limit : {1024.0f, 4.0f, 0.001f}) {
    ImageTable direct(limit);
    const int32_t dp = direct.add(file(png_path)), de = direct.add(file(exr_path));
    ASSERT_EQ(dp, cp);
    ASSERT_EQ(de, ce);
    direct.set_max_memory_mb(limit);
    // At 4 MB the quarter (1 MiB) holds the PNG's levels 2.. (levels 1.. are 1.4 MiB), then the
    // whole EXR (0.21 MiB); the PNG's levels 0-1 are read tile by tile from its tiled copy. At
    // 0.001 MB nothing is held whole: every level of the PNG tile by tile, its cache at its
    // minimum (16 tiles of 64^2 RGBA for a frame's worth of lookups: evicting all the time), the
    // EXR (untiled, automip'd by OIIO) through OIIO.
    EXPECT_EQ(direct.first_resident_level(dp), limit > 100.0f ? 0 : limit > 1.0f ? 2 : -1) << limit;
    EXPECT_EQ(direct.first_resident_level(de), limit > 1.0f ? 0 : -1) << limit;
    EXPECT_EQ(direct.tiled_levels(dp), limit > 100.0f ? 0 : limit > 1.0f ? 2 : 11) << limit;
    EXPECT_EQ(direct.tiled_levels(de), 0) << limit;
    for (const auto& [id, w, h] : {std::tuple{dp, pw, ph}, std::tuple{de, ew, eh}}) {
      int minified = 0;
      EXPECT_LT(largest_difference_at_every_scale(direct, cached, id, w, h, minified), 2e-6f) << id << " at " << limit;
      EXPECT_GT(minified, 1000);
    }
    if (limit < 100.0f) {
      EXPECT_GT(direct.tile_reads(), 100) << limit;
      EXPECT_LE(direct.tile_cache_bytes(), std::max<int64_t>(int64_t(limit * 1024 * 1024), 16 * 64 * 64 * 4)) << limit;
    }
  }
}

TEST(ImageTable, LevelsReadTileByTileGiveTheSameValuesFromTwoThreadsAsFromOne) {
  // An 8-bit RGB image above the tiled-copy size with none of its levels held whole (a limit of
  // 0.001 MB: the tile cache at its 16 tiles), looked up by two threads at once at magnified to
  // minified footprints: each lookup's value is the one a single thread gets, bit for bit, while
  // the threads evict each other's tiles.
  const int w = 1200, h = 1024;
  std::vector<uint8_t> pixels(size_t(w) * h * 3);
  for (size_t i = 0; i < pixels.size(); ++i) pixels[i] = uint8_t((i * 2246822519u >> 9) % 256u);
  const std::string path = write("threads.png", w, h, 3, pixels);
  ImageTable table(0.001f);
  const int32_t id = table.add(file(path, ImageColorSpace::Srgb));
  table.set_max_memory_mb(0.001f);
  ASSERT_EQ(table.first_resident_level(id), -1);
  ASSERT_GT(table.tiled_levels(id), 2);
  std::vector<TextureLookup> lookups;
  uint32_t state = 4242u;
  auto uniform = [&]() {
    state = state * 1664525u + 1013904223u;
    return float(state >> 8) * (1.0f / 16777216.0f);
  };
  for (int i = 0; i < 20000; ++i) {
    TextureLookup at;
    at.u = uniform(), at.v = uniform();
    const float size = 0.2f * std::pow(200.0f, uniform());
    at.dudx = size / float(w), at.dvdy = size / float(h);
    at.interpolation = TextureInterpolation(i % 3);
    lookups.push_back(at);
  }
  std::vector<float> one(lookups.size() * 4), two(lookups.size() * 4);
  for (size_t i = 0; i < lookups.size(); ++i) table.lookup(id, lookups[i], &one[i * 4]);
  const int64_t reads = table.tile_reads();
  auto half = [&](size_t begin) {
    for (int pass = 0; pass < 3; ++pass) {
      for (size_t i = begin; i < lookups.size(); i += 2) table.lookup(id, lookups[i], &two[i * 4]);
    }
  };
  std::thread a(half, 0), b(half, 1);
  a.join();
  b.join();
  EXPECT_EQ(std::memcmp(one.data(), two.data(), one.size() * sizeof(float)), 0);
  EXPECT_GT(table.tile_reads(), reads + 1000);  // the second round read its tiles again
  EXPECT_LE(table.tile_cache_bytes(), 16 * 64 * 64 * 3);
}

TEST(ImageTable, KindLookupsGiveTheGeneralLookupsBits) {
  // The lookups specialised per image kind (shading/held_lookup_kind.h) against the general path
  // (set_kind_lookups(false)), bit for bit, on 8-bit and float, RGB and RGBA images of power-of-two
  // and odd sides in sRGB, Linear and Non-Color, with each alpha setting: random (u, v) in and far
  // outside [0, 1], every interpolation and extension, footprints from 1/50 to 400 texels
  // stretched up to 16:1, degenerate derivatives (one or both axes zero), non-finite and far
  // coordinates, the Alpha output's unassociation; and an image whose finest levels are read tile
  // by tile (the specialised lookup's own fallback).
  struct Case {
    std::string name;
    int width, height, channels;
    bool u8;
    ImageColorSpace cs;
    ImageAlpha alpha;
    float limit;
  };
  const Case cases[] = {
      {"kind_srgb_pot.png", 64, 64, 3, true, ImageColorSpace::Srgb, ImageAlpha::Straight, 1024.0f},
      {"kind_data_odd.png", 37, 23, 3, true, ImageColorSpace::NonColor, ImageAlpha::Straight, 1024.0f},
      {"kind_rgba_srgb.png", 50, 32, 4, true, ImageColorSpace::Srgb, ImageAlpha::Straight, 1024.0f},
      {"kind_rgba_none.png", 31, 64, 4, true, ImageColorSpace::Linear, ImageAlpha::None, 1024.0f},
      {"kind_rgba_packed.png", 128, 8, 4, true, ImageColorSpace::Srgb, ImageAlpha::ChannelPacked, 1024.0f},
      {"kind_rgb.exr", 40, 40, 3, false, ImageColorSpace::Linear, ImageAlpha::Straight, 1024.0f},
      {"kind_rgba_odd.exr", 33, 17, 4, false, ImageColorSpace::Srgb, ImageAlpha::Straight, 1024.0f},
      {"kind_tiled.png", 1100, 1000, 3, true, ImageColorSpace::Srgb, ImageAlpha::Straight, 4.0f},
  };
  uint32_t state = 20261218u;
  auto uniform = [&]() {
    state = state * 1664525u + 1013904223u;
    return float(state >> 8) * (1.0f / 16777216.0f);
  };
  for (const Case& c : cases) {
    const size_t count = size_t(c.width) * size_t(c.height) * size_t(c.channels);
    std::string path;
    if (c.u8) {
      std::vector<uint8_t> pixels(count);
      for (size_t i = 0; i < count; ++i) pixels[i] = uint8_t((i * 2654435761u >> 7) % 256u);
      path = write(c.name, c.width, c.height, c.channels, pixels);
    } else {
      std::vector<float> pixels(count);
      for (size_t i = 0; i < count; ++i) pixels[i] = float((i * 7919u) % 1000u) / 300.0f;
      pixels[count / 2] = std::nanf("");  // a non-finite texel: zero after the lookup on both paths
      pixels[count / 3] = INFINITY;
      path = write(c.name, c.width, c.height, c.channels, pixels);
    }
    ImageTable kind(c.limit), general(c.limit);
    general.set_kind_lookups(false);
    const int32_t a = kind.add(file(path, c.cs, c.alpha)), b = general.add(file(path, c.cs, c.alpha));
    kind.set_max_memory_mb(c.limit);
    general.set_max_memory_mb(c.limit);
    ASSERT_TRUE(kind.kind_lookups(a)) << c.name;
    ASSERT_FALSE(general.kind_lookups(b)) << c.name;
    ASSERT_EQ(kind.first_resident_level(a), general.first_resident_level(b)) << c.name;
    int differ = 0, minified = 0, anisotropic = 0;
    for (int i = 0; i < 20000; ++i) {
      TextureLookup at;
      const bool far = i % 4 == 0;
      at.u = far ? uniform() * 8.0f - 4.0f : uniform() * 1.2f - 0.1f;
      at.v = far ? uniform() * 8.0f - 4.0f : uniform() * 1.2f - 0.1f;
      const float major = 0.02f * std::pow(20000.0f, uniform()), minor = major / (1.0f + 15.0f * uniform() * uniform());
      const float angle = uniform() * 6.2831853f;
      at.dudx = major * std::cos(angle) / float(c.width), at.dvdx = major * std::sin(angle) / float(c.height);
      at.dudy = -minor * std::sin(angle) / float(c.width), at.dvdy = minor * std::cos(angle) / float(c.height);
      switch (i % 23) {
        case 1: at.dudx = at.dvdx = 0.0f; break;  // degenerate derivatives
        case 2: at.dudy = at.dvdy = 0.0f; break;
        case 3: at.dudx = at.dvdx = at.dudy = at.dvdy = 0.0f; break;
        case 4: at.u = 2.0e5f; break;  // beyond the held reads' indexing
        case 5: at.v = std::nanf(""); break;
        default: break;
      }
      at.interpolation = TextureInterpolation((i / 3) % 3);
      at.extension = TextureExtension(i % 3);
      at.unassociate_alpha = (i / 9) % 2 == 1;
      minified += minor > 1.5f;
      anisotropic += major > 2.0f * minor;
      float x[4], y[4];
      kind.lookup(a, at, x);
      general.lookup(b, at, y);
      differ += std::memcmp(x, y, sizeof x) != 0;
    }
    EXPECT_EQ(differ, 0) << c.name;
    EXPECT_GT(minified, 5000) << c.name;
    EXPECT_GT(anisotropic, 2000) << c.name;
    if (c.limit < 100.0f) {
      EXPECT_GT(kind.tiled_levels(a), 0) << c.name;
      EXPECT_GT(kind.tile_reads(), 0) << c.name;
    }
  }
  // Kinds without a specialised lookup: UDIM, 1 and 2 channels, Filmic Log, nothing held.
  const std::string grey = write("kind_grey.png", 16, 16, 1, std::vector<uint8_t>(256, 100));
  const std::string rgb = write("kind_rgb_small.png", 16, 16, 3, std::vector<uint8_t>(768, 100));
  ImageTable table(1024.0f), none(0.001f);
  const int32_t g = table.add(file(grey)), f = table.add(file(rgb, ImageColorSpace::FilmicLog));
  const int32_t n = none.add(file(rgb));
  table.set_max_memory_mb(1024.0f);
  none.set_oiio_only(true);
  none.set_max_memory_mb(0.001f);
  EXPECT_FALSE(table.kind_lookups(g));
  EXPECT_FALSE(table.kind_lookups(f));
  EXPECT_FALSE(none.kind_lookups(n));
}

TEST(ImageTable, TheCacheStaysWithinItsMemoryLimit) {
  // 1024 x 1024 RGBA float (16 MiB) read through a 4 MB cache.
  const int size = 1024;
  std::vector<float> pixels(size_t(size) * size * 4);
  for (size_t i = 0; i < pixels.size(); ++i) pixels[i] = float(i % 97) / 97.0f;
  const std::string path = write("large.exr", size, size, 4, pixels);
  ImageTable table(4.0f);
  const int32_t id = table.add(file(path));
  float rgba[4];
  for (int j = 0; j < size; j += 8) {
    for (int i = 0; i < size; i += 8) table.lookup(id, at_texel(i, j, size, size), rgba);
  }
  EXPECT_GT(table.cache_memory_bytes(), 0);
  EXPECT_LE(table.cache_memory_bytes(), int64_t(4.4 * 1024 * 1024));
}


TEST(ImageTable, ImagesCallTheKindLookupsTheTableChoseAndFollowItsLimit) {
  // Images (the core's side) calls a held image's kind lookup directly, with the kinds it took
  // from the table at its last set_max_memory_mb. Its lookups give the table's own bits, with the
  // levels held (kind lookups), after a limit that holds nothing (the kinds gone: a kept stale one
  // would read released levels) and after the first limit again.
  constexpr int kWidth = 128, kHeight = 96;
  std::vector<uint8_t> pixels(size_t(kWidth) * kHeight * 3);
  uint32_t state = 12345u;
  auto next = [&]() { return state = state * 1664525u + 1013904223u; };
  for (uint8_t& p : pixels) p = uint8_t(next() >> 24);
  const ImageDesc desc = file(write("images_direct.png", kWidth, kHeight, 3, pixels), ImageColorSpace::Srgb);
  Images images;
  const int32_t id = images.add(desc);
  ImageTable table;
  const int32_t tid = table.add(desc);
  auto uniform = [&](float lo, float hi) { return lo + (hi - lo) * float(next() >> 8) * (1.0f / 16777216.0f); };
  auto compare = [&](const char* what) {
    int differ = 0;
    for (int k = 0; k < 6000; ++k) {
      TextureLookup at;
      at.u = uniform(-2.0f, 3.0f), at.v = uniform(-2.0f, 3.0f);
      const float scale = std::exp2(uniform(-9.0f, 1.0f));
      at.dudx = scale * uniform(-1.0f, 1.0f), at.dvdx = scale * uniform(-1.0f, 1.0f);
      at.dudy = scale * uniform(-1.0f, 1.0f), at.dvdy = scale * uniform(-1.0f, 1.0f);
      at.interpolation = TextureInterpolation(next() % 3);
      at.extension = TextureExtension(next() % 3);
      float direct[4], own[4];
      images.lookup(id, at, direct);
      table.lookup(tid, at, own);
      differ += std::memcmp(direct, own, sizeof direct) != 0;
    }
    EXPECT_EQ(differ, 0) << what;
  };
  images.set_max_memory_mb(64.0f);
  table.set_max_memory_mb(64.0f);
  ASSERT_TRUE(table.kind_lookups(tid));
  compare("levels held");
  images.set_max_memory_mb(0.001f);
  table.set_max_memory_mb(0.001f);
  ASSERT_FALSE(table.kind_lookups(tid));
  compare("nothing held");
  images.set_max_memory_mb(64.0f);
  table.set_max_memory_mb(64.0f);
  compare("held again");
  EXPECT_TRUE(images.warnings().empty());
}
}  // namespace
}  // namespace morpho
