// Tiled, MIP-mapped copies of large scanline images: made once per file version, tiled and
// MIP-mapped, and read through the image table with the same texels, colour and alpha handling
// as the file itself.
#include "shading/tiled_texture.h"

#include <gtest/gtest.h>

#include <OpenImageIO/imageio.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <thread>

#include "shading/color_util.h"
#include "shading/image_table.h"

namespace morpho {
namespace {

namespace fs = std::filesystem;

// Points MORPHO_TEXTURE_CACHE_DIR at a fresh folder for one test.
class CopiesIn {
 public:
  explicit CopiesIn(const std::string& name)
      : dir_(fs::temp_directory_path() / ("morpho_tiled_texture_test_" + std::to_string(::getpid())) / name) {
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    ::setenv("MORPHO_TEXTURE_CACHE_DIR", (dir_ / "copies").c_str(), 1);
  }
  ~CopiesIn() {
    ::unsetenv("MORPHO_TEXTURE_CACHE_DIR");
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  fs::path dir() const { return dir_; }

 private:
  fs::path dir_;
};

constexpr int kWidth = 1100, kHeight = 1000;  // above kTiledCopyMinPixels, not a power of two

// 8-bit RGBA, straight alpha as PNG stores it: (i, j) from the top.
uint8_t texel(int i, int j, int c) {
  switch (c) {
    case 0: return uint8_t((i * 7 + j) % 256);
    case 1: return uint8_t((j * 5) % 256);
    case 2: return uint8_t((i ^ j) % 256);
    default: return uint8_t(64 + (i + 3 * j) % 192);
  }
}

std::string write_png(const fs::path& path) {
  std::vector<uint8_t> pixels(size_t(kWidth) * kHeight * 4);
  for (int j = 0; j < kHeight; ++j)
    for (int i = 0; i < kWidth; ++i)
      for (int c = 0; c < 4; ++c) pixels[(size_t(j) * kWidth + i) * 4 + c] = texel(i, j, c);
  auto out = OIIO::ImageOutput::create(path.string());
  OIIO::ImageSpec spec(kWidth, kHeight, 4, OIIO::TypeDesc::UINT8);
  spec.alpha_channel = 3;
  spec.attribute("oiio:UnassociatedAlpha", 1);
  EXPECT_TRUE(out && out->open(path.string(), spec));
  EXPECT_TRUE(out->write_image(OIIO::TypeDesc::UINT8, pixels.data()));
  out->close();
  return path.string();
}

TextureLookup at_texel(int i, int j) {
  TextureLookup at;
  at.u = (float(i) + 0.5f) / float(kWidth);
  at.v = 1.0f - (float(j) + 0.5f) / float(kHeight);
  at.interpolation = TextureInterpolation::Closest;
  return at;
}

ImageDesc file(const std::string& path, ImageColorSpace cs) {
  ImageDesc d;
  d.name = fs::path(path).filename().string();
  d.path = path;
  d.colorspace = cs;
  return d;
}

TEST(TiledTexture, ALargeScanlineImageGetsOneTiledMipmappedCopyPerVersion) {
  CopiesIn copies("versions");
  const std::string png = write_png(copies.dir() / "large.png");
  const TiledTexture tiled = tiled_texture_for(png, true);
  ASSERT_TRUE(tiled.problem.empty()) << tiled.problem;
  ASSERT_TRUE(tiled.converted);
  EXPECT_EQ(fs::path(tiled.path).parent_path(), copies.dir() / "copies");
  auto input = OIIO::ImageInput::open(tiled.path);
  ASSERT_TRUE(input);
  EXPECT_EQ(input->spec().tile_width, 64);
  EXPECT_EQ(input->spec().width, kWidth);
  // Stored uncompressed: a render reads its tiles and resident levels without inflating them.
  EXPECT_EQ(input->spec().get_string_attribute("compression"), "none");
  int levels = 1;
  for (OIIO::ImageSpec spec; input->seek_subimage(0, levels, spec);) ++levels;
  EXPECT_EQ(levels, 11);  // 1100 -> 550 -> ... -> 1
  input.reset();

  // The same version is found again, not remade (the same file, not a new one renamed into
  // place), and its use is recorded in its modification time for the cache's pruning; another
  // alpha handling is another copy.
  const auto inode = [](const std::string& path) {
    struct stat st {};
    return ::stat(path.c_str(), &st) == 0 ? st.st_ino : ino_t(0);
  };
  const ino_t made = inode(tiled.path);
  const auto long_ago = fs::last_write_time(tiled.path) - std::chrono::hours(48);
  fs::last_write_time(tiled.path, long_ago);
  EXPECT_EQ(tiled_texture_for(png, true).path, tiled.path);
  EXPECT_EQ(inode(tiled.path), made);
  EXPECT_GT(fs::last_write_time(tiled.path), long_ago + std::chrono::hours(47));
  EXPECT_NE(tiled_texture_for(png, false).path, tiled.path);
  // A changed file is a new version.
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  write_png(png);
  fs::last_write_time(png, fs::last_write_time(png) + std::chrono::seconds(1));
  EXPECT_NE(tiled_texture_for(png, true).path, tiled.path);
}

// A file of `bytes` bytes last modified `age` ago.
void write_file(const fs::path& path, size_t bytes, std::chrono::seconds age) {
  std::ofstream(path, std::ios::binary) << std::string(bytes, 'x');
  fs::last_write_time(path, fs::file_time_type::clock::now() - age);
}

TEST(TiledTexture, TheCacheRemovesTheLeastRecentlyUsedCopiesBeyondItsBudgetButNoneInUse) {
  CopiesIn copies("prune");
  const fs::path dir = copies.dir() / "copies";
  fs::create_directories(dir);
  using std::chrono::hours;
  write_file(dir / "oldest-1.tx", 100, hours(3));
  write_file(dir / "older-2.tx", 100, hours(2));
  write_file(dir / "in_use-3.tx", 100, std::chrono::seconds(10));
  write_file(dir / "notes.txt", 1000, hours(5));               // not a copy: never touched
  write_file(dir / "killed-4.tx.part-12-0", 500, hours(49));   // left by a killed writer
  write_file(dir / "writing-5.tx.part-13-0", 500, std::chrono::seconds(1));  // being written

  // 300 bytes of copies, budget 250: the least recently used one goes, and the stale partial.
  PrunedCopies pruned = prune_tiled_texture_cache(dir.string(), 250, kTiledCopyKeepRecent);
  EXPECT_EQ(pruned.bytes_left, 200u);
  EXPECT_FALSE(fs::exists(dir / "oldest-1.tx"));
  EXPECT_TRUE(fs::exists(dir / "older-2.tx"));
  EXPECT_FALSE(fs::exists(dir / "killed-4.tx.part-12-0"));
  EXPECT_TRUE(fs::exists(dir / "writing-5.tx.part-13-0"));
  EXPECT_EQ(pruned.removed.size(), 2u);

  // Budget 0: everything not used within the last hour goes; the copy in use stays.
  pruned = prune_tiled_texture_cache(dir.string(), 0, kTiledCopyKeepRecent);
  EXPECT_FALSE(fs::exists(dir / "older-2.tx"));
  EXPECT_TRUE(fs::exists(dir / "in_use-3.tx"));
  EXPECT_TRUE(fs::exists(dir / "notes.txt"));
  EXPECT_EQ(pruned.bytes_left, 100u);

  // Within budget nothing goes; a missing folder is no error.
  write_file(dir / "again-6.tx", 100, hours(9));
  EXPECT_TRUE(prune_tiled_texture_cache(dir.string(), 1000, kTiledCopyKeepRecent).removed.empty());
  EXPECT_TRUE(prune_tiled_texture_cache((dir / "missing").string(), 0, kTiledCopyKeepRecent).removed.empty());
}

TEST(TiledTexture, TheCacheBudgetComesFromTheEnvironmentInMegabytes) {
  ::setenv("MORPHO_TEXTURE_CACHE_MB", "1.5", 1);
  EXPECT_EQ(tiled_texture_cache_limit_bytes(), 1572864u);
  ::setenv("MORPHO_TEXTURE_CACHE_MB", "lots", 1);  // unreadable: the default
  EXPECT_EQ(tiled_texture_cache_limit_bytes(), kTiledCopyDefaultLimitMB * 1024 * 1024);
  ::unsetenv("MORPHO_TEXTURE_CACHE_MB");
  EXPECT_EQ(tiled_texture_cache_limit_bytes(), kTiledCopyDefaultLimitMB * 1024 * 1024);
}

// Writing a copy prunes the folder: with a zero budget the previous, long unused copies go and
// the new one stays.
TEST(TiledTexture, WritingACopyPrunesTheCacheToItsBudget) {
  CopiesIn copies("prune_on_write");
  const fs::path dir = copies.dir() / "copies";
  fs::create_directories(dir);
  write_file(dir / "stale-7.tx", 4096, std::chrono::hours(30));
  ::setenv("MORPHO_TEXTURE_CACHE_MB", "0", 1);
  const TiledTexture tiled = tiled_texture_for(write_png(copies.dir() / "large.png"), true);
  ::unsetenv("MORPHO_TEXTURE_CACHE_MB");
  ASSERT_TRUE(tiled.converted) << tiled.problem;
  EXPECT_TRUE(fs::exists(tiled.path));
  EXPECT_FALSE(fs::exists(dir / "stale-7.tx"));
}

TEST(TiledTexture, SmallTiledOrUnreadableImagesAndCopiesOffAreReadAsTheyAre) {
  CopiesIn copies("as_is");
  const std::string png = write_png(copies.dir() / "large.png");
  const TiledTexture tiled = tiled_texture_for(png, true);
  ASSERT_TRUE(tiled.converted);
  EXPECT_EQ(tiled_texture_for(tiled.path, true).path, tiled.path);  // already tiled and MIP-mapped
  const std::string missing = (copies.dir() / "missing.png").string();
  EXPECT_EQ(tiled_texture_for(missing, true).path, missing);
  const fs::path small = copies.dir() / "small.png";
  {
    auto out = OIIO::ImageOutput::create(small.string());
    OIIO::ImageSpec spec(64, 64, 3, OIIO::TypeDesc::UINT8);
    std::vector<uint8_t> pixels(64 * 64 * 3, 90);
    ASSERT_TRUE(out && out->open(small.string(), spec) && out->write_image(OIIO::TypeDesc::UINT8, pixels.data()));
  }
  EXPECT_EQ(tiled_texture_for(small.string(), true).path, small.string());
  ::setenv("MORPHO_TEXTURE_CACHE_DIR", "off", 1);
  EXPECT_EQ(tiled_texture_for(png, true).path, png);
}

TEST(TiledTexture, TheCopyReadsAsTheFileWithItsColourAndAlpha) {
  CopiesIn copies("parity");
  const std::string srgb_png = write_png(copies.dir() / "srgb.png");
  const std::string data_png = write_png(copies.dir() / "data.png");
  ImageTable table;
  const int32_t srgb = table.add(file(srgb_png, ImageColorSpace::Srgb));  // premultiplied when read
  const int32_t data = table.add(file(data_png, ImageColorSpace::NonColor));  // straight, not decoded
  EXPECT_TRUE(table.warnings().empty());
  EXPECT_EQ(std::distance(fs::directory_iterator(copies.dir() / "copies"), fs::directory_iterator()), 2);
  for (const auto& [i, j] : {std::pair{0, 0}, {1099, 0}, {0, 999}, {517, 333}, {1098, 998}, {64, 63}}) {
    float rgba[4];
    const float a = float(texel(i, j, 3)) / 255.0f;
    table.lookup(data, at_texel(i, j), rgba);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(rgba[c], float(texel(i, j, c)) / 255.0f, 1e-6f) << i << " " << j << " " << c;
    EXPECT_NEAR(rgba[3], a, 1e-6f);
    table.lookup(srgb, at_texel(i, j), rgba);
    EXPECT_NEAR(rgba[3], a, 1e-6f);
    for (int c = 0; c < 3; ++c) {
      // Premultiplied in 8 bits when read (OIIO's rounding: within one code of the exact
      // product), decoded after the lookup (image_table.h).
      const float exact = float(texel(i, j, c)) * a;
      const float lo = svm::srgb_to_linear((std::ceil(exact) - 1.0f) / 255.0f);
      const float hi = svm::srgb_to_linear((std::floor(exact) + 1.0f) / 255.0f);
      EXPECT_TRUE(rgba[c] >= lo - 1e-6f && rgba[c] <= hi + 1e-6f) << i << " " << j << " " << c << ": " << rgba[c];
    }
  }
}

TEST(TiledTexture, FilteredLookupsOfTheCopyMatchTheCachesOwnMipmaps) {
  CopiesIn copies("filtered");
  const std::string png = write_png(copies.dir() / "filtered.png");
  const std::string srgb_png = write_png(copies.dir() / "filtered_srgb.png");
  ImageTable copied;
  const int32_t a = copied.add(file(png, ImageColorSpace::NonColor));
  const int32_t a_srgb = copied.add(file(srgb_png, ImageColorSpace::Srgb));
  ::setenv("MORPHO_TEXTURE_CACHE_DIR", "off", 1);
  ImageTable direct;  // the file itself, through autotile and automip
  const int32_t b = direct.add(file(png, ImageColorSpace::NonColor));
  const int32_t b_srgb = direct.add(file(srgb_png, ImageColorSpace::Srgb));
  for (float footprint : {0.0f, 4.0f / kWidth, 32.0f / kWidth}) {
    for (const auto& [i, j] : {std::pair{200, 300}, {700, 900}, {0, 999}, {517, 333}}) {
      TextureLookup at = at_texel(i, j);
      at.interpolation = TextureInterpolation::Linear;
      at.dudx = at.dvdy = footprint;
      float x[4], y[4];
      copied.lookup(a_srgb, at, x);
      direct.lookup(b_srgb, at, y);
      for (int c = 0; c < 4; ++c) EXPECT_NEAR(x[c], y[c], footprint == 0.0f ? 1e-6f : 2e-2f) << "srgb " << footprint << " " << c;
    }
    for (const auto& [i, j] : {std::pair{200, 300}, {700, 900}}) {
      TextureLookup at = at_texel(i, j);
      at.interpolation = TextureInterpolation::Linear;
      at.dudx = at.dvdy = footprint;
      float x[4], y[4];
      copied.lookup(a, at, x);
      direct.lookup(b, at, y);
      for (int c = 0; c < 4; ++c) EXPECT_NEAR(x[c], y[c], footprint == 0.0f ? 1e-6f : 2e-2f) << footprint << " " << c;
    }
  }
}

}  // namespace
}  // namespace morpho

namespace morpho {
namespace {

TEST(TiledTexture, LargePixelArraysAreReadFromACopyThatMatchesTheMemoryImage) {
  CopiesIn copies("pixels");
  // Blender's rows bottom-up, straight 8-bit RGBA (a packed PNG), and float RGBA premultiplied.
  std::vector<uint8_t> bytes(size_t(kWidth) * kHeight * 4);
  std::vector<float> floats(bytes.size());
  for (int j = 0; j < kHeight; ++j)
    for (int i = 0; i < kWidth; ++i)
      for (int c = 0; c < 4; ++c) {
        const size_t at = (size_t(kHeight - 1 - j) * kWidth + i) * 4 + c;
        bytes[at] = texel(i, j, c);
        floats[at] = float(texel(i, j, c)) / 255.0f * (c == 3 ? 1.0f : float(texel(i, j, 3)) / 255.0f);
      }
  auto desc = [&](bool u8, ImageColorSpace cs) {
    ImageDesc d;
    d.name = u8 ? "Packed.png" : "Generated";
    d.width = kWidth, d.height = kHeight, d.channels = 4;
    if (u8) d.pixels_u8 = bytes.data();
    else d.pixels_f32 = floats.data(), d.pixels_premultiplied = true;
    d.colorspace = cs;
    return d;
  };
  ImageTable copied;
  const int32_t a[3] = {copied.add(desc(true, ImageColorSpace::Srgb)), copied.add(desc(true, ImageColorSpace::NonColor)),
                        copied.add(desc(false, ImageColorSpace::Linear))};
  for (const std::string& w : copied.warnings()) ADD_FAILURE() << w;
  ASSERT_TRUE(fs::is_directory(copies.dir() / "copies"));
  EXPECT_EQ(std::distance(fs::directory_iterator(copies.dir() / "copies"), fs::directory_iterator()), 3);
  ::setenv("MORPHO_TEXTURE_CACHE_DIR", "off", 1);
  ImageTable memory;
  const int32_t b[3] = {memory.add(desc(true, ImageColorSpace::Srgb)), memory.add(desc(true, ImageColorSpace::NonColor)),
                        memory.add(desc(false, ImageColorSpace::Linear))};
  for (int k = 0; k < 3; ++k) {
    for (const auto& [i, j] : {std::pair{0, 0}, {1099, 0}, {0, 999}, {517, 333}, {1098, 998}}) {
      for (const bool unassociate : {false, true}) {
        TextureLookup at = at_texel(i, j);
        at.unassociate_alpha = unassociate;
        float x[4], y[4];
        copied.lookup(a[k], at, x);
        memory.lookup(b[k], at, y);
        for (int c = 0; c < 4; ++c) EXPECT_NEAR(x[c], y[c], 1e-6f) << k << " " << i << " " << j << " " << c;
      }
    }
  }
  // The straight Non-Color bytes come back as stored (not premultiplied, rows not flipped).
  float rgba[4];
  copied.lookup(a[1], at_texel(517, 333), rgba);
  EXPECT_NEAR(rgba[0], float(texel(517, 333, 0)) / 255.0f, 1e-6f);
  EXPECT_NEAR(rgba[3], float(texel(517, 333, 3)) / 255.0f, 1e-6f);
}

}  // namespace
}  // namespace morpho
