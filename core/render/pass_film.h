// The film of the passes beyond Combined (render/passes.h): one buffer per pass asked for,
// accumulated by that pass's rule, resolved into Blender's passes. Like the Film, each pixel
// belongs to one tile, so tiles write without locks.
//
// Per pixel the renderer calls add_centre() once (the pixel-centre ray, for the CentreSample
// passes) and, for every camera sample, add_sample() with the primary hit's data and the
// integrator's PassContributions (the light passes) into the pixel's PixelSums, which
// add_pixel() adds to the film once the pixel's samples (of this range) are taken.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "base/pixel_buffer.h"
#include "render/cryptomatte.h"
#include "render/data_passes.h"
#include "render/pass_contributions.h"
#include "render/pass_pixels.h"
#include "render/passes.h"
#include "render/spectral_basis.h"

namespace morpho {

struct NamedPass {
  std::string name;         // Blender's pass name ("Depth", "CryptoObject00", ...)
  std::string channel_ids;  // Blender's channel ids, one letter per channel ("Z", "XYZ", "rgba")
  PassPixels pixels;        // width * height * channels (a range of the film's one block)
  int channels() const { return int(channel_ids.size()); }
};

class PassFilm {
 public:
  // basis may be null (no spectral work); keep_parts keeps each light pass's RGB and spectral
  // parts apart (the hybrid passes). settings.cryptomatte_levels must be >= 1 when a
  // Cryptomatte pass is asked for (the renderer drops them with a warning otherwise).
  PassFilm(int width, int height, const PassSettings& settings, const SpectralBasis* basis, bool keep_parts);

  bool empty() const { return buffers_.empty(); }
  bool needs_centre() const { return needs_centre_; }
  bool needs_samples() const { return needs_samples_; }
  // The light passes the integrator fills (light_pass_bit), colours the film divides by included.
  uint32_t light_mask() const { return light_mask_; }

  // One pixel's per-sample passes summed over its samples where they are made (the stack of the
  // tile loop, not the frame's buffers), so the film is written once per pixel, not once per
  // sample. The light passes' spectral parts are summed as spectra where the basis is linear
  // and the same for every sample (Sampled: XYZ is a fixed weighted sum of the bins) and
  // converted to XYZ once per pixel; Composite (clamped per sample) and Hero (each sample its
  // own wavelengths) convert every sample. Sized for one film (make_pixel_sums).
  class PixelSums {
   public:
    PixelSums() = default;

   private:
    friend class PassFilm;
    uint32_t count = 0;
    uint32_t spectra = 0;  // light_pass_bit of the passes whose spectrum sum got a sample
    SampleDataSums data;   // Mist, Normal, UV, Vector: added by DataPasses::add_sample
    std::vector<float> light;  // light_stride_ floats as the film's light block, then the spectra summed
  };
  PixelSums make_pixel_sums() const;

  void add_centre(int x, int y, const PrimaryData& d);
  // One camera sample of pixel (x, y) into its sums: its data passes as `data` makes them from
  // its ray and hit (normals: the integrator's, or null), added where they are made;
  // `light` may be null (no light pass asked for). wavelengths: Hero's. Cryptomatte's ranks go
  // to the film at once (their order matters).
  void add_sample(PixelSums& sums, int x, int y, const DataPasses& data, const Ray& ray, const Hit& hit,
                  const CameraHitNormals* normals, const PassContributions* light, const PathWavelengths* wavelengths);
  // The same from a hit's PrimaryData (DataPasses::evaluate's, or made by hand in tests).
  void add_sample(PixelSums& sums, int x, int y, const PrimaryData& d, const PassContributions* light,
                  const PathWavelengths* wavelengths);
  // Adds the pixel's sums to the film and clears them for its next samples. A film whose pixel
  // takes all its samples in one range gets the sums bit for bit (0 + s = s); a pixel of several
  // ranges (progressive) sums each range first.
  void add_pixel(int x, int y, PixelSums& sums);
  // One camera sample added at once (tests, a single sample).
  void add_sample(int x, int y, const PrimaryData& d, const PassContributions* light, const PathWavelengths* wavelengths);

  // The passes as Blender names them, in catalogue order; rows as Film::resolve orders them.
  // Data and Cryptomatte passes are resolved in place and handed over (a frame-sized buffer
  // costs page faults): call it once.
  std::vector<NamedPass> resolve(bool rows_bottom_up = false);

 private:
  struct Buffer {
    PassKind kind;
    int stride = 0;                  // floats per pixel (of each level)
    // One, or one per pair of Cryptomatte ranks; a light pass: its RGB sums (3 floats a pixel)
    // and, where it keeps the parts (stride 6), its spectral part's XYZ sums. Each a range of block_.
    std::vector<float*> levels;
    size_t level_floats = 0;  // floats of each level
    float* total = nullptr;   // a light pass with parts: its total's range of block_ (written at resolve)
    int offset = 0;  // a light pass: its floats within PixelSums::light
  };
  Buffer* find(PassKind kind) { return by_kind_[int(kind)]; }
  const Buffer* find(PassKind kind) const { return by_kind_[int(kind)]; }
  CryptomattePixel crypto_pixel(Buffer& b, size_t i) const;
  // A sample's Cryptomatte IDs into pixel i's ranks; its light passes into the pixel's sums.
  void add_ranks(size_t i, const float (&crypto)[3]);
  void add_light(PixelSums& sums, const PassContributions& light, const PathWavelengths* wavelengths);
  // The light passes `kinds` (sorted), each as its total and, where it keeps them, its RGB and
  // spectral parts, in that order.
  std::vector<NamedPass> resolve_lights(const std::vector<PassKind>& kinds, bool rows_bottom_up);

  int width_, height_;
  // Every pass's buffers in one frame block (render/pass_pixels.h: a buffer of its own per pass
  // faulted its size rounded up to a 2 MiB huge page); resolve() hands its ranges out.
  std::shared_ptr<PixelBuffer> block_;
  const SpectralBasis* basis_;
  bool keep_parts_;
  int crypto_slots_ = 0;  // (id, weight) pairs per pixel and Cryptomatte type
  bool needs_centre_ = false, needs_samples_ = false;
  uint32_t light_mask_ = 0;
  std::vector<PassKind> requested_;
  std::vector<Buffer> buffers_;
  Buffer* by_kind_[kPassKindCount] = {};
  float* base_[kPassKindCount] = {};  // each buffer's first level, for the per-sample writes
  // Frame-sized, so kept between renders as the pass buffers are (base/pixel_buffer.h): in the
  // heap each render faulted its 0.59 MB afresh (384x384), 144 page faults of 4 KiB per array.
  using Counts = std::vector<uint32_t, UninitializedAllocator<uint32_t>>;
  Counts count_;          // camera samples per pixel
  Counts vector_weight_;  // camera samples per pixel that hit (Vector)
  // The light passes, each with its own buffers (Buffer::levels, resolved in place): a pixel's
  // samples are summed in PixelSums::light first, light_stride_ floats (each pass's stride at
  // its offset), and added once per pixel.
  int light_stride_ = 0;
  std::vector<Buffer*> light_buffers_;
  // PixelSums::light: where each light pass's spectrum sum starts (after light_stride_), -1 where
  // it is not summed as a spectrum; its size.
  bool sum_spectra_ = false;
  int spectrum_offset_[kPassKindCount];
  int pixel_light_floats_ = 0;
  // Per light pass (bit i of light_mask_: kind kFirstLightPass + i), what a sample's visit needs
  // in one load: its offset in PixelSums::light, its spectrum sum's (-1: none) and whether it
  // keeps an XYZ part.
  struct LightTarget {
    int offset = 0, spectrum = -1;
    bool xyz = false;
  };
  LightTarget light_targets_[kLightPassCount];
};

}  // namespace morpho
