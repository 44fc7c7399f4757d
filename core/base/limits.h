// The limits every input meets at the boundary (bindings, Scene::add_*, Camera/Light
// construction, the renderer), in one place so docs/ROBUSTNESS.md can list them. Each one keeps
// a product, a recursion or an allocation inside what the core handles; values outside are
// rejected with a message naming the key and the range (or clamped with a warning where the
// issue's users expect a render, see each comment).
#pragma once

#include <cstddef>
#include <cstdint>

namespace morpho::limits {

// Camera: Blender's own resolution limit per axis; and at most 2^28 pixels per frame (16384 x
// 16384), beyond which the film alone needs > 5 GiB: a clear error instead of std::bad_alloc.
inline constexpr int kMaxResolution = 65536;
inline constexpr int64_t kMaxPixels = int64_t(1) << 28;
inline constexpr int kMaxResolutionPercentage = 32767;  // Blender's

// Render settings. Samples: Cycles' limit. Threads: more than the machine has only wastes
// memory; above the hardware concurrency the renderer uses the hardware concurrency.
inline constexpr int kMaxSamples = 1 << 24;
inline constexpr int kMaxThreads = 1024;
inline constexpr int kMaxTileSize = 65536;
// Bounces as Blender's UI allows them (Max Depth <= 1024). The Whitted integrator recurses once
// per specular bounce (~7 KB of stack each, a TBB worker has 4 MiB), so the renderer follows at
// most kMaxRecursionDepth and says so in the render's warnings.
inline constexpr int kMaxDepth = 1024;
inline constexpr int kMaxRecursionDepth = 128;
// Secondary rays per camera sample: glass inside glass splits every path in two per bounce,
// 2^depth rays; past this budget a path's remaining branches are cut (counted, and warned of).
inline constexpr uint32_t kMaxRaysPerCameraSample = 1u << 12;
inline constexpr int kMaxBenchmarkRepeats = 1000;
// benchmark_path_rays logs every ray of its camera samples (~100 bytes per bounce).
inline constexpr int64_t kMaxBenchmarkCameraSamples = int64_t(1) << 22;

// Geometry: every coordinate a ray can start from stays far inside Embree's valid range
// (|x| <= 1.8e18, its FLT_LARGE), scaled by up to 1e6 for offsets and instance inverses.
inline constexpr float kMaxCoordinate = 1e12f;
// An instance whose 3x3 part has a determinant below this (scale ~1e-10 per axis) is skipped:
// its inverse, which Embree applies to every ray, would overflow.
inline constexpr float kMinInstanceDeterminant = 1e-30f;
// Motion blur: keys of a camera or object motion and steps of a deforming mesh
// (RTC_MAX_TIME_STEP_COUNT; Cycles' motion steps give at most 2^7 + 1), and the points of the
// shutter curve (Blender samples its curve at 256).
inline constexpr size_t kMaxMotionKeys = 129;
inline constexpr size_t kMaxShutterCurvePoints = 4096;

// Radiometry: the premultiplied radiance of a light, the world or an emission element
// (colour x strength x unit factor). Samples are clamped to kMaxSampleValue before the film sums
// them, so a float pixel sum of up to kMaxSamples samples stays finite.
inline constexpr float kMaxEmission = 1e20f;
inline constexpr float kMaxSampleValue = 1e20f;

// Spectra and optics: nesting of "sum" spectra (and anything else recursive), the parts of one
// description in all, tabulated entries, CSV file size, refractive index magnitude (real and
// imaginary parts; every measured material is below 100) and the film ambient's range.
inline constexpr int kMaxSpectrumNesting = 32;
inline constexpr int kMaxSpectrumParts = 4096;
inline constexpr int64_t kMaxTableEntries = 1 << 20;
inline constexpr int64_t kMaxCsvBytes = int64_t(64) << 20;
inline constexpr float kMaxSpectrumValue = 1e30f;
inline constexpr double kMaxRefractiveIndex = 1e3;
inline constexpr double kMinAmbientIndex = 1e-2;
inline constexpr int kMaxFilmLayers = 256;
inline constexpr int kMaxMaterialElements = 256;

}  // namespace morpho::limits
