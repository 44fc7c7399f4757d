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
                        const std::vector<std::pair<std::string, std::string>>& attributes) {
  const size_t pixels = size_t(width) * height, bands = wavelengths_nm.size();
  bool sizes_match = width >= 1 && height >= 1 && rgba.size() == pixels * 4 && spectrum.size() == pixels * bands;
  size_t channels = 4 + bands;
  for (const ExrLayer& layer : layers) {
    sizes_match &= !layer.channel_ids.empty() && layer.pixels.size() == pixels * layer.channel_ids.size();
    channels += layer.channel_ids.size();
  }
  if (!sizes_match) throw InputError("spectral EXR: image, spectrum and pass sizes do not match");

  OIIO::ImageSpec spec(width, height, int(channels), OIIO::TypeDesc::FLOAT);
  spec.channelnames = {"R", "G", "B", "A"};
  for (float l : wavelengths_nm) spec.channelnames.push_back(spectral_channel_name(l));
  for (const ExrLayer& layer : layers)
    for (char id : layer.channel_ids) spec.channelnames.push_back(layer.name + "." + id);
  spec.alpha_channel = 3;
  spec.attribute("spectralLayoutVersion", "1.0");
  spec.attribute("emissiveUnits", "W.m^-2.sr^-1");
  spec.attribute("compression", "zip");
  for (const auto& [name, value] : attributes) spec.attribute(name, value);

  std::vector<float> interleaved(pixels * channels);
  for (int y = 0; y < height; ++y) {
    const size_t source_row = size_t(rows_bottom_up ? height - 1 - y : y) * size_t(width);
    for (int x = 0; x < width; ++x) {
      const size_t i = source_row + size_t(x), o = size_t(y) * size_t(width) + size_t(x);
      float* dst = &interleaved[o * channels];
      dst = std::copy_n(&rgba[4 * i], 4, dst);
      dst = std::copy_n(&spectrum[i * bands], bands, dst);
      for (const ExrLayer& layer : layers) {
        const size_t c = layer.channel_ids.size();
        dst = std::copy_n(&layer.pixels[i * c], c, dst);
      }
    }
  }
  auto out = OIIO::ImageOutput::create(path);
  if (!out || !out->open(path, spec) || !out->write_image(OIIO::TypeDesc::FLOAT, interleaved.data())) {
    const std::string error = out ? out->geterror() : OIIO::geterror();
    throw InputError("spectral EXR: cannot write '" + path + "': " + error);
  }
  out->close();
}

}  // namespace morpho
