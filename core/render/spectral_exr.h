// Spectral OpenEXR output in the layout of Fichet, Pacanowski and Wilkie 2021 ("An OpenEXR
// Layout for Spectral Images", JCGT 10(3)): R, G, B, A for ordinary viewers plus one emissive
// channel per wavelength named "S0.<wavelength with a decimal comma>nm" (e.g. "S0.550,000000nm"),
// and the attributes spectralLayoutVersion = "1.0" and emissiveUnits. Written through OIIO.
//
// Further layers (Blender's passes) are channels "<pass>.<channel id>" ("Depth.Z", "Normal.X",
// "CryptoObject00.r"), the names Blender's multilayer reader parses as passes of an unnamed
// layer, so Blender opens the file with Combined (R, G, B, A) and those passes. Its reader
// skips the wavelength channels (their last token is not a channel letter): spectral tools
// (oiiotool, pbrt-v4, colour-science) read them.
#pragma once

#include <span>
#include <string>
#include <utility>
#include <vector>

namespace morpho {

struct ExrLayer {
  std::string name;             // "Depth"
  std::string channel_ids;      // "Z": one letter per channel
  std::span<const float> pixels;  // width * height * channel_ids.size(), rows as rgba's
};

// rgba: width*height*4 floats; spectrum: width*height*wavelengths.size() floats; both row 0 at
// the top, or at the bottom with rows_bottom_up (the file is always written top-first, as EXR
// viewers expect). attributes: extra string metadata (e.g. Cryptomatte manifests). Throws
// InputError when the file cannot be written (the message names the path).
void write_spectral_exr(const std::string& path, int width, int height, std::span<const float> rgba,
                        std::span<const float> spectrum, const std::vector<float>& wavelengths_nm,
                        bool rows_bottom_up = false, std::span<const ExrLayer> layers = {},
                        const std::vector<std::pair<std::string, std::string>>& attributes = {});

std::string spectral_channel_name(float wavelength_nm);

}  // namespace morpho
