#include "color/smooth_rgb_basis.h"

#include "color/csv.h"
#include "color/embedded_data.h"
#include "color/illuminant.h"
#include "color/spectrum_tabulated.h"

namespace morpho {

const DenseSpectrum& smooth_rgb_basis(int channel) {
  static const DenseSpectrum* basis = [] {
    static DenseSpectrum s[3];
    const char* file = "smooth_rgb_basis.csv";
    const CsvTable table = parse_csv(embedded_data_text(file), file);
    const char* columns[3] = {"rho_r", "rho_g", "rho_b"};
    for (int c = 0; c < 3; ++c) {
      const DenseSpectrum rho(TabulatedSpectrum::from_csv(table, columns[c]));
      s[c] = srgb_white_emission() * rho;
    }
    return s;
  }();
  return basis[channel];
}

DenseSpectrum spectrum_from_linear_srgb_smooth(Rgb rgb) {
  DenseSpectrum out;
  for (int c = 0; c < 3; ++c) out += smooth_rgb_basis(c) * rgb[c];
  return out;
}

}  // namespace morpho
