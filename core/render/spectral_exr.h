// Spectral OpenEXR output in the layout of Fichet, Pacanowski and Wilkie 2021 ("An OpenEXR
// Layout for Spectral Images", JCGT 10(3)): R, G, B, A for ordinary viewers plus one emissive
// channel per wavelength named "S0.<wavelength with a decimal comma>nm" (e.g. "S0.550,000000nm"),
// and the attributes spectralLayoutVersion = "1.0" and emissiveUnits. Written through OIIO.
#pragma once

#include <span>
#include <string>
#include <vector>

namespace morpho {

// rgba: width*height*4 floats; spectrum: width*height*wavelengths.size() floats; both row 0 at
// the top, or at the bottom with rows_bottom_up (the file is always written top-first, as EXR
// viewers expect). Throws InputError when the file cannot be written (the message names the path).
void write_spectral_exr(const std::string& path, int width, int height, std::span<const float> rgba,
                        std::span<const float> spectrum, const std::vector<float>& wavelengths_nm,
                        bool rows_bottom_up = false);

std::string spectral_channel_name(float wavelength_nm);

}  // namespace morpho
