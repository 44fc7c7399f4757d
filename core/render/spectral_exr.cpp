#include "render/spectral_exr.h"

#include <OpenImageIO/imageio.h>

#include <algorithm>

#include "base/error.h"

namespace morpho {

std::string spectral_channel_name(float wavelength_nm) {
  std::string value = std::to_string(wavelength_nm);  // "%f": six decimals, like the reference code
  std::replace(value.begin(), value.end(), '.', ',');
  return "S0." + value + "nm";
}

void write_spectral_exr(const std::string& path, int width, int height, std::span<const float> rgba,
                        std::span<const float> spectrum, const std::vector<float>& wavelengths_nm,
                        bool rows_bottom_up, std::span<const ExrLayer> layers,
                        const std::vector<std::pair<std::string, std::string>>& attributes, const ExrWindow& window) {
  const size_t pixels = size_t(width) * height, bands = wavelengths_nm.size();
  bool sizes_match = width >= 1 && height >= 1 && rgba.size() == pixels * 4 && spectrum.size() == pixels * bands;
  size_t channels = 4 + bands;
  for (const ExrLayer& layer : layers) {
    sizes_match &= !layer.channel_ids.empty() && layer.pixels.size() == pixels * layer.channel_ids.size();
    channels += layer.channel_ids.size();
  }
  if (!sizes_match) throw InputError("spectral EXR: image, spectrum and pass sizes do not match");

  OIIO::ImageSpec spec(width, height, int(channels), OIIO::TypeDesc::FLOAT);
  if (window.frame_width > 0 && window.frame_height > 0) {
    if (window.x0 < 0 || window.y0 < 0 || window.x0 + width > window.frame_width || window.y0 + height > window.frame_height) {
      throw InputError("spectral EXR: the image does not lie inside its frame");
    }
    spec.x = window.x0;
    spec.y = window.y0;
    spec.full_x = spec.full_y = 0;
    spec.full_width = window.frame_width;
    spec.full_height = window.frame_height;
  }
  spec.channelnames = {"R", "G", "B", "A"};
  for (float l : wavelengths_nm) spec.channelnames.push_back(spectral_channel_name(l));
  for (const ExrLayer& layer : layers)
    for (char id : layer.channel_ids) spec.channelnames.push_back(layer.name + "." + id);
  spec.alpha_channel = 3;
  spec.attribute("spectralLayoutVersion", "1.0");
  spec.attribute("emissiveUnits", "W.m^-2.sr^-1");
  // Lossless zip at level 1: measured on the passes bench's 192x192 file (157 channels) 3.7x
  // less CPU time than zlib's default level 6 for a file 3 % larger.
  spec.attribute("compression", "zip:1");
  for (const auto& [name, value] : attributes) spec.attribute(name, value);

  auto out = OIIO::ImageOutput::create(path);
  auto fail = [&]() {
    const std::string error = out ? out->geterror() : OIIO::geterror();
    throw InputError("spectral EXR ('spectral_exr'): cannot write '" + path + "': " + error);
  };
  if (!out || !out->open(path, spec)) fail();
  // A band of rows at a time (a multiple of the 16 rows a zip block holds): a frame-sized
  // interleaved copy of every channel cost more in page faults than the copy itself.
  constexpr int kBandRows = 32;
  std::vector<float> interleaved(size_t(std::min(height, kBandRows)) * size_t(width) * channels);
  for (int y0 = 0; y0 < height; y0 += kBandRows) {
    const int y1 = std::min(height, y0 + kBandRows);
    for (int y = y0; y < y1; ++y) {
      const size_t source_row = size_t(rows_bottom_up ? height - 1 - y : y) * size_t(width);
      for (int x = 0; x < width; ++x) {
        const size_t i = source_row + size_t(x), o = size_t(y - y0) * size_t(width) + size_t(x);
        // Pointers, not &span[i]: without bands the spectrum is empty (UBSan: a reference to null).
        float* dst = interleaved.data() + o * channels;
        dst = std::copy_n(rgba.data() + 4 * i, 4, dst);
        dst = std::copy_n(spectrum.data() + i * bands, bands, dst);
        for (const ExrLayer& layer : layers) {
          const size_t c = layer.channel_ids.size();
          dst = std::copy_n(layer.pixels.data() + i * c, c, dst);
        }
      }
    }
    // Scanline numbers are the data window's (spec.y: a farm tile sits inside its frame).
    if (!out->write_scanlines(spec.y + y0, spec.y + y1, 0, OIIO::TypeDesc::FLOAT, interleaved.data())) fail();
  }
  out->close();
}

}  // namespace morpho
