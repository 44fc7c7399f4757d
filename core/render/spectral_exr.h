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

// Where the image lies in its frame: a render region is written as its own pixels (the EXR's
// data window) inside the whole frame (its display window), as OpenEXR places crops. The
// default, an empty frame, is the whole image.
struct ExrWindow {
  int x0 = 0, y0 = 0;                      // the image's top-left pixel in the frame
  int frame_width = 0, frame_height = 0;  // 0: the image is the frame
};

// rgba: width*height*4 floats; spectrum: width*height*wavelengths.size() floats; both row 0 at
// the top, or at the bottom with rows_bottom_up (the file is always written top-first, as EXR
// viewers expect). attributes: extra string metadata (e.g. Cryptomatte manifests). Throws
// InputError when the file cannot be written (the message names the path).
void write_spectral_exr(const std::string& path, int width, int height, std::span<const float> rgba,
                        std::span<const float> spectrum, const std::vector<float>& wavelengths_nm,
                        bool rows_bottom_up = false, std::span<const ExrLayer> layers = {},
                        const std::vector<std::pair<std::string, std::string>>& attributes = {},
                        const ExrWindow& window = {});

std::string spectral_channel_name(float wavelength_nm);

}  // namespace morpho
