#include "color/spectrum_dense.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "base/error.h"
#include "color/spectrum_tabulated.h"

namespace morpho {

DenseSpectrum::DenseSpectrum(std::span<const float> values) {
  if (values.size() != static_cast<size_t>(kSize))
    throw InputError("dense spectrum needs " + std::to_string(kSize) + " values (360-830 nm at 1 nm), got " +
                     std::to_string(values.size()));
  std::copy(values.begin(), values.end(), values_.begin());
}

DenseSpectrum::DenseSpectrum(const TabulatedSpectrum& tabulated) {
  for (int i = 0; i < kSize; ++i) {
    const double v = tabulated(wavelength_nm(i));
    // Beyond float range the value would become Inf, and every product with it NaN.
    if (!(std::abs(v) <= double(std::numeric_limits<float>::max()))) {
      throw InputError("tabulated spectrum: values must stay within float range (|v| <= 3.4e38; " + std::to_string(v) + " at " +
                       std::to_string(int(wavelength_nm(i))) + " nm)");
    }
    values_[i] = static_cast<float>(v);
  }
}

double DenseSpectrum::integral(double a_nm, double b_nm) const {
  a_nm = std::max(a_nm, static_cast<double>(kMinWavelengthNm));
  b_nm = std::min(b_nm, static_cast<double>(kMaxWavelengthNm));
  if (!(b_nm > a_nm)) return 0.0;
  // Exact integral of the piecewise-linear interpolant: sum of trapezoids over the pieces.
  double total = 0.0;
  double x0 = a_nm;
  while (x0 < b_nm) {
    const double next_node = std::floor(x0) + 1.0;
    const double x1 = std::min(next_node, b_nm);
    // The piece [node, node + 1] that contains [x0, x1].
    const int i = std::clamp(static_cast<int>(std::floor(x0)) - kMinWavelengthNm, 0, kSize - 2);
    const double v0 = values_[i], v1 = values_[i + 1];
    const double node = kMinWavelengthNm + i;
    const double f0 = v0 + (x0 - node) * (v1 - v0), f1 = v0 + (x1 - node) * (v1 - v0);
    total += 0.5 * (f0 + f1) * (x1 - x0);
    x0 = x1;
  }
  return total;
}

float DenseSpectrum::max_value() const { return *std::max_element(values_.begin(), values_.end()); }
float DenseSpectrum::min_value() const { return *std::min_element(values_.begin(), values_.end()); }

double DenseSpectrum::sum() const {
  double s = 0.0;
  for (float v : values_) s += v;
  return s;
}

DenseSpectrum& DenseSpectrum::operator+=(const DenseSpectrum& o) {
  for (int i = 0; i < kSize; ++i) values_[i] += o.values_[i];
  return *this;
}
DenseSpectrum& DenseSpectrum::operator-=(const DenseSpectrum& o) {
  for (int i = 0; i < kSize; ++i) values_[i] -= o.values_[i];
  return *this;
}
DenseSpectrum& DenseSpectrum::operator*=(const DenseSpectrum& o) {
  for (int i = 0; i < kSize; ++i) values_[i] *= o.values_[i];
  return *this;
}
DenseSpectrum& DenseSpectrum::operator*=(float s) {
  for (float& v : values_) v *= s;
  return *this;
}

}  // namespace morpho
