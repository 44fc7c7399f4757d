#include "render/render_outputs.h"

#include "base/error.h"
#include "base/oiio_plugin.h"
#include "render/cryptomatte.h"
#include "render/spectral_exr.h"
#include "render/spectral_image.h"

namespace morpho {

void drop_unavailable_passes(PassSettings& passes, IntegratorKind integrator, std::vector<std::string>& warnings) {
  const bool light_written = integrator == IntegratorKind::Path;
  std::string light;
  for (PassKind k : passes.passes)
    if (pass_info(k).light) light += std::string(light.empty() ? "" : ", ") + pass_info(k).name;
  if (!light.empty() && !light_written) {
    warnings.push_back("the light passes (" + light + ") are written by the Path Tracing integrator only, not by " +
                       integrator_kind_name(integrator) + " (Render > Light Paths > Integrator)");
  }
  if (passes.has(PassKind::AmbientOcclusion) && light_written && !(passes.ao_distance > 0.0f)) {
    warnings.push_back("the AO pass is black: the world's AO distance is 0 (World > Ambient Occlusion > Distance)");
  }
  const bool crypto = passes.has(PassKind::CryptoObject) || passes.has(PassKind::CryptoMaterial) || passes.has(PassKind::CryptoAsset);
  if (crypto && passes.cryptomatte_levels < 1) {
    warnings.push_back("Cryptomatte with " + std::to_string(passes.cryptomatte_levels) +
                       " levels writes nothing: set Levels to at least 1 (View Layer > Passes > Cryptomatte)");
  } else if (crypto && passes.cryptomatte_levels > kMaxCryptomatteLevels) {
    warnings.push_back("Cryptomatte levels are capped at " + std::to_string(kMaxCryptomatteLevels) + " (as in Cycles)");
  }
  std::erase_if(passes.passes, [&](PassKind k) {
    return (pass_info(k).light && !light_written) || (pass_info(k).rule == PassRule::Cryptomatte && passes.cryptomatte_levels < 1);
  });
}

void write_spectral_output(const RenderSettings& settings, RenderResult& result) {
  std::vector<float> wavelengths = result.film_wavelengths_nm;
  if (wavelengths.empty()) {
    wavelengths = uniform_bin_centres_nm(settings.spectral.lambda_min_nm, settings.spectral.lambda_max_nm, settings.spectral.samples);
  }
  const FilmPasses& p = result.passes;
  const SpectralImage image = spectral_image(settings.spectral_exr_content, p.combined, p.rgb_part, p.spectrum, wavelengths);
  result.spectral_exr = image.stats;
  std::vector<ExrLayer> layers;
  for (const NamedPass& pass : result.named_passes)
    layers.push_back({pass.name, pass.channel_ids, std::span<const float>(pass.pixels.data(), pass.pixels.size())});
  std::vector<std::pair<std::string, std::string>> attributes = {
      {"morphoSpectrumContent", spectral_exr_content_name(settings.spectral_exr_content)},
      {"morphoSpectrumBins", "each channel is the mean radiance over a " + std::to_string(image.bin_width_nm) +
                                 " nm bin centred at its wavelength; XYZ = sum of channel * CIE 1931 CMF integrated over the bin"}};
  if (settings.spectral_exr_content == SpectralExrContent::Complete) {
    attributes.push_back({"morphoSpectrumRgbPart", "upsampled as an illuminant by Jakob-Hanika 2019 (sigmoid * D65), "
                                                   "scaled within the CMFs' span so the XYZ equals Combined's"});
  }
  for (const CryptomatteManifest& m : result.cryptomatte) {
    const std::string name = pass_info(m.kind).name;
    const std::string prefix = cryptomatte_metadata_prefix(name);
    attributes.push_back({prefix + "name", name});
    attributes.push_back({prefix + "hash", "MurmurHash3_32"});
    attributes.push_back({prefix + "conversion", "uint32_to_float32"});
    attributes.push_back({prefix + "manifest", m.manifest});
  }
  // Written by the OpenImageIO plugin (base/oiio_plugin.h), loaded here on a process's first spectral EXR.
  const std::string error = oiio_api("the spectral EXR")
                                .write_spectral_exr(settings.spectral_exr_path, result.width, result.height, p.combined,
                                                    image.values, wavelengths, settings.rows_bottom_up, layers, attributes,
                                                    ExrWindow{result.x0, result.y0, result.frame_width, result.frame_height});
  if (!error.empty()) throw InputError(error);
}

}  // namespace morpho
