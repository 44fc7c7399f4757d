// Importance sampling of a world that varies per direction (a node program: an HDR environment,
// a sky with a sun): a 2D piecewise-constant distribution over an equal-angle latitude-longitude
// grid, as pbrt-v4's ImageInfiniteLight and Cycles' background map (Map Resolution) do. Each
// cell's value is the largest luminance of the world at its corners (shared with its
// neighbours: one evaluation per cell) times sin(theta), so directions are drawn in proportion
// to the light they bring (and a cell a sun touches is drawn as a sun cell); a bright sun in an
// HDR is found by next-event estimation instead of by chance.
//
// Directions: theta = pi v from +z, phi = 2 pi u from +x (any bijection works: the map is built
// from the world's own radiance per direction). Density: pdf(w) = pdf(u, v) / (2 pi^2 sin theta),
// the same for sampling and for MIS evaluation of a BSDF ray that escapes.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include "base/math.h"
#include "base/rgb.h"

namespace morpho {

class WorldMap {
 public:
  WorldMap() = default;  // empty: no map
  // Evaluates `radiance` at the corners of a width x (width / 2) grid (rows in parallel).
  WorldMap(int width, const std::function<Rgb(Vec3)>& radiance);
  // The map whose cells() are `cells` (height x width, height = width / 2, rows from +z): the
  // same map, bit for bit, as the one those cells came from (a farm's export builds a frame's
  // map once and its tiles read it: farm/morpho_farm/tile_render.py). Cells must be finite and
  // >= 0 (std::invalid_argument otherwise, or for a size that is not width x width / 2).
  WorldMap(int width, std::vector<float> cells);

  bool empty() const { return integral_ <= 0.0f; }
  int width() const { return width_; }
  int height() const { return height_; }
  // The world's mean luminance over the sphere from the map (what the light sampler weighs it
  // by): an upper estimate, by the cells a bright feature only partly covers.
  float mean_luminance() const;

  // A direction for u and its solid-angle density; false where the map is black.
  bool sample(Vec2 u, Vec3& direction, float& pdf) const;
  float pdf(Vec3 direction) const;
  // Each cell's value (luminance x sin theta), height x width, rows from +z.
  const std::vector<float>& cells() const { return func_; }

 private:
  void build_distribution();  // the CDFs and the integral from func_

  int width_ = 0, height_ = 0;
  std::vector<float> func_;            // height x width cell values (luminance x sin theta)
  std::vector<float> conditional_cdf_;  // height x (width + 1): per row, normalised
  std::vector<float> marginal_cdf_;     // height + 1, normalised
  std::vector<float> row_sum_;          // height
  float total_ = 0.0f;                  // sum of func_
  float integral_ = 0.0f;               // integral of func over [0, 1]^2: total / (width height)
};

// The map for `key` (a hash of everything the world's radiance per direction depends on: its
// program and the versions of its images, the origin, the camera, the width; SceneLights makes
// it), shared by the renders that ask for the same key: a viewport redraw, a re-render or an
// animation's next frame with an unchanged world reuses it instead of evaluating the world
// (width + 1) x (width / 2 + 1) times again (1.9-2.5 s per render for the textured Fig. 2a's HDR
// world). The last kKeptWorldMaps maps are kept (4 MiB each at width 1024).
constexpr size_t kKeptWorldMaps = 2;
std::shared_ptr<const WorldMap> shared_world_map(uint64_t key, int width, const std::function<Rgb(Vec3)>& radiance);
// Keeps `map` as the map for `key`, as if shared_world_map had built it (a farm tile given its
// frame's map: the render then finds it instead of evaluating the world).
void keep_world_map(uint64_t key, std::shared_ptr<const WorldMap> map);
// How many maps shared_world_map has built in this process (tests, diagnostics).
uint64_t world_maps_built();

}  // namespace morpho
