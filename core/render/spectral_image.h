// The spectral EXR's image: per pixel, the spectral radiance in uniform wavelength bins (each
// channel is the mean over its bin, centred at its wavelength), either
//   Complete     - the whole pixel: the spectral part plus the RGB part upsampled as an
//                  illuminant by Jakob and Hanika 2019 (scale * sigmoid(l) * D65(l) / Y_D65, the
//                  form spectral mode gives an RGB light), so a researcher gets the scene's
//                  spectrum everywhere, not only where spectral elements are; or
//   SpectralPart - the spectral part alone (the RGB part is absent: 0 where the scene is RGB).
//
// The file's colour is exact: XYZ = sum_c S_c * integral over bin c of the CIE 1931 CMFs equals
// Combined's XYZ per pixel. The RGB part's upsampling (the table's sigmoid, sampled at the bin
// centres) misses its RGB's XYZ by the fit and binning error (< 1 %); it is removed by scaling
// the RGB part's spectrum by 1 + sum_k c_k w_k(l) / max w_k, a smooth change in the CMFs' span
// that solves the three equations (c from a 3x3 system per pixel). The spectral part gets the
// same treatment against the rest of Combined's XYZ: a no-op for the Sampled basis (its film
// values are the bins the XYZ came from), a small one for Composite's 5 nm channels, and for
// Hero the gap between its bucketed film and its per-sample XYZ, which is Monte Carlo noise
// that shrinks with the samples. Stats report the largest change of each part.
#pragma once

#include <span>
#include <string>
#include <vector>

#include "base/pixel_buffer.h"

namespace morpho {

enum class SpectralExrContent { Complete, SpectralPart };
SpectralExrContent spectral_exr_content_from_name(const std::string& name);  // "complete", "spectral_part"
const char* spectral_exr_content_name(SpectralExrContent content);

struct SpectralImageStats {
  double max_relative_error_before = 0.0;  // largest |XYZ(file) - XYZ(Combined)| / |XYZ(Combined)| before correction
  double max_rgb_correction = 0.0;         // largest |factor - 1| applied to a channel of the RGB part
  double max_spectral_correction = 0.0;    // ... of the spectral part
};

struct SpectralImage {
  std::vector<float> wavelengths_nm;
  float bin_width_nm = 0.0f;
  PixelBuffer values;  // pixels * bands
  SpectralImageStats stats;
};

// combined: pixels * 4 (RGBA). rgb_part: pixels * 3, or empty when the whole of Combined is
// the RGB part (no spectral work). spectral: pixels * wavelengths.size() of the spectral part at
// `wavelengths_nm` (uniform bins), or empty. Complete content needs `combined` and uses
// Jakob-Hanika's table (color/upsampling_jakob_hanika.h).
SpectralImage spectral_image(SpectralExrContent content, std::span<const float> combined, std::span<const float> rgb_part,
                             std::span<const float> spectral, const std::vector<float>& wavelengths_nm);

// The wavelengths of a render without a spectral basis: the centres of `bins` uniform bins.
std::vector<float> uniform_bin_centres_nm(float lambda_min_nm, float lambda_max_nm, int bins);

}  // namespace morpho
