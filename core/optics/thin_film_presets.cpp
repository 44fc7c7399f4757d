#include "optics/thin_film_presets.h"

#include <array>
#include <cmath>

#include "base/error.h"
#include "base/limits.h"

namespace morpho {
namespace {

using Builder = ThinFilm (*)(double design_wavelength_nm, int pairs);

ThinFilm gold_on_copper(double thickness_nm) {
  return ThinFilm({FilmLayer{RefractiveIndex::material("Au"), thickness_nm}}, RefractiveIndex::material("Cu"));
}

// Pigmented butterfly cuticle, n = 1.56 + 0.06i (Vukusic et al., Proc. R. Soc. B 266:1403, 1999).
const ComplexIndex kPigmentedCuticle{1.56, 0.06};

struct Preset {
  ThinFilmPresetInfo info;
  Builder build;
};

const std::array<Preset, 8> kPresets = {{
    {{"gold_500nm_on_copper", "500 nm gold film on copper (Dong et al. 2006, Fig. 1 and 2a)",
      "Dong et al., CGI 2006; Au, Cu: Johnson & Christy 1972", false, 0.0, 0},
     [](double, int) { return gold_on_copper(500.0); }},
    {{"gold_300nm_on_copper", "300 nm gold film on copper (Dong et al. 2006, Fig. 2b)",
      "Dong et al., CGI 2006; Au, Cu: Johnson & Christy 1972", false, 0.0, 0},
     [](double, int) { return gold_on_copper(300.0); }},
    {{"gold_30nm_on_copper", "30 nm gold film on copper: thin enough to be partly transparent",
      "ours, for comparison with the paper's opaque films; Au, Cu: Johnson & Christy 1972", false, 0.0, 0},
     [](double, int) { return gold_on_copper(30.0); }},
    {{"tio2_sio2_quarter_wave", "(TiO2 SiO2)^N quarter-wave mirror on fused silica, in air",
      "Macleod, Thin-Film Optical Filters; TiO2: Siefke et al. 2016; SiO2: Malitson 1965", true, 550.0, 5},
     [](double design, int pairs) {
       return quarter_wave_stack(RefractiveIndex::material("TiO2"), RefractiveIndex::material("SiO2"), pairs,
                                 design, RefractiveIndex::material("SiO2"));
     }},
    {{"mgf2_antireflection_on_glass", "quarter-wave MgF2 anti-reflection coating on fused silica",
      "Macleod, Thin-Film Optical Filters; MgF2: Dodge 1984; SiO2: Malitson 1965", true, 550.0, 0},
     [](double design, int) {
       const RefractiveIndex mgf2 = RefractiveIndex::material("MgF2");
       return ThinFilm({FilmLayer{mgf2, design / (4.0 * mgf2.at(design).real())}}, RefractiveIndex::material("SiO2"));
     }},
    {{"soap_film_400nm", "400 nm water film in air (a soap bubble wall)",
      "water: Hale & Querry 1973", false, 0.0, 0},
     [](double, int) { return ThinFilm({FilmLayer{RefractiveIndex::material("water"), 400.0}}, 1.0); }},
    {{"morpho_like_chitin_air",
      "N chitin lamellae separated by air, quarter-wave for a blue peak, on pigmented cuticle",
      "chitin: Leertouwer et al. 2011; cuticle 1.56+0.06i: Vukusic et al. 1999; quarter-wave design ours",
      true, 480.0, 6},
     [](double design, int pairs) {
       return quarter_wave_stack(RefractiveIndex::material("chitin"), 1.0, pairs, design, kPigmentedCuticle);
     }},
    {{"jewel_beetle_like", "16-layer chitin multilayer with alternating 1.70 / 1.60 index, on chitin",
      "Chrysochroa fulgidissima green: 16 layers, n 1.6-1.7, peak ~530 nm (Stavenga et al., Phil. Trans. "
      "R. Soc. B 366:709, 2011); quarter-wave thicknesses ours",
      true, 530.0, 8},
     [](double design, int pairs) {
       return quarter_wave_stack(1.70, 1.60, pairs, design, RefractiveIndex::material("chitin"));
     }},
}};

const Preset& find_preset(std::string_view name) {
  for (const Preset& p : kPresets) {
    if (p.info.name == name) return p;
  }
  std::string valid;
  for (const Preset& p : kPresets) valid += (valid.empty() ? "" : ", ") + std::string(p.info.name);
  throw InputError("unknown thin-film preset '" + std::string(name) + "' (valid: " + valid + ")");
}

}  // namespace

std::span<const ThinFilmPresetInfo> thin_film_presets() {
  static const std::array<ThinFilmPresetInfo, kPresets.size()> infos = [] {
    std::array<ThinFilmPresetInfo, kPresets.size()> out{};
    for (std::size_t i = 0; i < kPresets.size(); ++i) out[i] = kPresets[i].info;
    return out;
  }();
  return infos;
}

std::vector<std::string> thin_film_preset_names() {
  std::vector<std::string> names;
  for (const Preset& p : kPresets) names.emplace_back(p.info.name);
  return names;
}

const ThinFilmPresetInfo& thin_film_preset_info(std::string_view name) { return find_preset(name).info; }

ThinFilm thin_film_preset(std::string_view name, const ThinFilmPresetOptions& options) {
  const Preset& preset = find_preset(name);
  if (!std::isfinite(options.design_wavelength_nm) || options.design_wavelength_nm < 0.0 || options.design_wavelength_nm > 1e5 ||
      options.pairs < 0 || options.pairs > limits::kMaxFilmLayers / 2) {
    throw InputError("thin-film preset '" + std::string(name) +
                     "': design wavelength (at most 1e5 nm) and pairs (at most " + std::to_string(limits::kMaxFilmLayers / 2) +
                         ") must be positive (0 selects the default)");
  }
  const double design = options.design_wavelength_nm > 0.0 ? options.design_wavelength_nm
                                                           : preset.info.default_design_wavelength_nm;
  const int pairs = options.pairs > 0 ? options.pairs : preset.info.default_pairs;
  return preset.build(design, pairs);
}

ThinFilm quarter_wave_stack(const RefractiveIndex& high, const RefractiveIndex& low, int pairs,
                            double design_wavelength_nm, const RefractiveIndex& substrate,
                            const RefractiveIndex& ambient) {
  if (pairs < 1 || pairs > 1000) throw InputError("quarter-wave stack: pairs must be in 1..1000");
  if (!std::isfinite(design_wavelength_nm) || design_wavelength_nm <= 0.0) {
    throw InputError("quarter-wave stack: design wavelength must be finite and > 0 nm");
  }
  const double d_high = design_wavelength_nm / (4.0 * high.at(design_wavelength_nm).real());
  const double d_low = design_wavelength_nm / (4.0 * low.at(design_wavelength_nm).real());
  std::vector<FilmLayer> layers;
  layers.reserve(2 * static_cast<std::size_t>(pairs));
  for (int i = 0; i < pairs; ++i) {
    layers.push_back({high, d_high});
    layers.push_back({low, d_low});
  }
  return ThinFilm(std::move(layers), substrate, ambient);
}

}  // namespace morpho
