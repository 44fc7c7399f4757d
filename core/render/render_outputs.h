// What a render writes besides Combined, decided and written around the tiles so the renderer
// stays a tile loop: which passes can be made (the rest is reported), and the spectral EXR.
#pragma once

#include <string>
#include <vector>

#include "render/passes.h"
#include "render/renderer.h"

namespace morpho {

// Drops the passes this render cannot make (light passes under the Whitted integrator, which
// does not fill PassContributions; Cryptomatte with no levels), each reason once in `warnings`.
void drop_unavailable_passes(PassSettings& passes, IntegratorKind integrator, std::vector<std::string>& warnings);

// The spectral EXR of a finished render (settings.spectral_exr_path): the spectrum of
// spectral_image.h, Combined, result.named_passes and, for Cryptomatte, the manifest metadata
// under the layer names Crypto*. Fills result.spectral_exr; throws InputError when the file
// cannot be written.
void write_spectral_output(const RenderSettings& settings, RenderResult& result);

}  // namespace morpho
