#include "render/spectral_exr.h"

#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <string>

#include <unistd.h>

#include "base/error.h"

namespace morpho {
namespace {

TEST(SpectralExr, ChannelNamesFollowFichetEtAl) {
  EXPECT_EQ(spectral_channel_name(550.0f), "S0.550,000000nm");
  EXPECT_EQ(spectral_channel_name(387.5f), "S0.387,500000nm");
}

TEST(SpectralExr, RoundTripsBitExactThroughOiio) {
  const int w = 3, h = 2;
  const std::vector<float> wl{400.0f, 500.0f, 600.0f, 700.0f};
  std::vector<float> rgba(w * h * 4), spectrum(w * h * wl.size());
  for (size_t i = 0; i < rgba.size(); ++i) rgba[i] = 0.1f * float(i) + 1e-3f;
  for (size_t i = 0; i < spectrum.size(); ++i) spectrum[i] = 1.0f / (1.0f + float(i));
  // One file per process: several worktrees' test runs share /tmp.
  const std::string path =
      (std::filesystem::temp_directory_path() / ("morpho_spectral_exr_test_" + std::to_string(getpid()) + ".exr")).string();
  write_spectral_exr(path, w, h, rgba, spectrum, wl);

  auto in = OIIO::ImageInput::open(path);
  ASSERT_TRUE(in);
  const OIIO::ImageSpec& spec = in->spec();
  ASSERT_EQ(spec.nchannels, 8);
  EXPECT_EQ(spec.get_string_attribute("spectralLayoutVersion"), "1.0");
  std::vector<float> pixels(size_t(w) * h * spec.nchannels);
  ASSERT_TRUE(in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, pixels.data()));
  // EXR sorts channels by name; find each by name and compare every value exactly.
  for (size_t b = 0; b < wl.size(); ++b) {
    const int c = spec.channelindex(spectral_channel_name(wl[b]));
    ASSERT_GE(c, 0);
    for (int i = 0; i < w * h; ++i) EXPECT_EQ(pixels[size_t(i) * spec.nchannels + c], spectrum[i * wl.size() + b]);
  }
  const int g = spec.channelindex("G");
  for (int i = 0; i < w * h; ++i) EXPECT_EQ(pixels[size_t(i) * spec.nchannels + g], rgba[4 * i + 1]);
  in->close();
  std::remove(path.c_str());
}

TEST(SpectralExr, PassesAreBlenderStyleChannelsAndAttributesAreKept) {
  const int w = 2, h = 1;
  const std::vector<float> wl{500.0f, 600.0f};
  const std::vector<float> rgba(w * h * 4, 0.5f), spectrum(w * h * 2, 0.25f);
  const std::vector<float> depth{1.0f, 2.0f}, normal{0, 0, 1, 0, 1, 0};
  const ExrLayer layers[] = {{"Depth", "Z", depth}, {"Normal", "XYZ", normal}};
  const std::string path = (std::filesystem::temp_directory_path() / "morpho_spectral_exr_layers.exr").string();
  write_spectral_exr(path, w, h, rgba, spectrum, wl, /*rows_bottom_up=*/false, layers, {{"cryptomatte/0123456/name", "CryptoObject"}});
  auto in = OIIO::ImageInput::open(path);
  ASSERT_TRUE(in);
  const OIIO::ImageSpec& spec = in->spec();
  ASSERT_EQ(spec.nchannels, 4 + 2 + 1 + 3);
  EXPECT_EQ(spec.get_string_attribute("cryptomatte/0123456/name"), "CryptoObject");
  std::vector<float> pixels(size_t(w) * h * spec.nchannels);
  ASSERT_TRUE(in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, pixels.data()));
  const int z = spec.channelindex("Depth.Z"), ny = spec.channelindex("Normal.Y");
  ASSERT_GE(z, 0);
  ASSERT_GE(ny, 0);
  EXPECT_EQ(pixels[size_t(spec.nchannels) + z], 2.0f);
  EXPECT_EQ(pixels[size_t(spec.nchannels) + ny], 1.0f);
  in->close();
  std::remove(path.c_str());
  const std::vector<float> short_depth{1.0f};
  const ExrLayer bad[] = {{"Depth", "Z", short_depth}};
  EXPECT_THROW(write_spectral_exr(path, w, h, rgba, spectrum, wl, false, bad), InputError);
}

TEST(SpectralExr, ARegionIsItsOwnPixelsInsideTheWholeFrame) {
  // A farm tile: 2x1 pixels at (3, 1) of a 6x4 frame; the data window holds them, the display
  // window is the frame (what the farm's merge pastes by).
  const int w = 2, h = 1;
  const std::vector<float> wl{500.0f};
  const std::vector<float> rgba{0.1f, 0.2f, 0.3f, 1.0f, 0.4f, 0.5f, 0.6f, 1.0f}, spectrum{0.7f, 0.8f};
  const std::string path =
      (std::filesystem::temp_directory_path() / ("morpho_spectral_exr_window_" + std::to_string(getpid()) + ".exr")).string();
  write_spectral_exr(path, w, h, rgba, spectrum, wl, false, {}, {}, ExrWindow{3, 1, 6, 4});
  auto in = OIIO::ImageInput::open(path);
  ASSERT_TRUE(in);
  const OIIO::ImageSpec spec = in->spec();
  EXPECT_EQ(spec.x, 3);
  EXPECT_EQ(spec.y, 1);
  EXPECT_EQ(spec.width, 2);
  EXPECT_EQ(spec.height, 1);
  EXPECT_EQ(spec.full_x, 0);
  EXPECT_EQ(spec.full_y, 0);
  EXPECT_EQ(spec.full_width, 6);
  EXPECT_EQ(spec.full_height, 4);
  std::vector<float> pixels(size_t(w) * h * spec.nchannels);
  ASSERT_TRUE(in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, pixels.data()));
  EXPECT_EQ(pixels[size_t(spec.nchannels) + spec.channelindex("R")], 0.4f);
  EXPECT_EQ(pixels[size_t(spec.nchannels) + spec.channelindex(spectral_channel_name(500.0f))], 0.8f);
  in->close();
  std::remove(path.c_str());
  EXPECT_THROW(write_spectral_exr(path, w, h, rgba, spectrum, wl, false, {}, {}, ExrWindow{5, 1, 6, 4}), InputError);
}

TEST(SpectralExr, UnwritablePathIsAnInputError) {
  EXPECT_THROW(write_spectral_exr("/nonexistent-dir/x.exr", 1, 1, std::vector<float>(4), {}, {}), InputError);
}

}  // namespace
}  // namespace morpho
