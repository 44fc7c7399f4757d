#include "render/lights/world_map.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <deque>
#include <mutex>
#include <stdexcept>
#include <string>

#include <tbb/parallel_for.h>

namespace morpho {
namespace {

// Index of the interval of a normalised CDF (n + 1 entries) that holds u, and u's place in it.
int find_interval(const float* cdf, int n, float u, float& fraction) {
  const int i = int(std::upper_bound(cdf, cdf + n + 1, u) - cdf) - 1;
  const int k = std::clamp(i, 0, n - 1);
  const float width = cdf[k + 1] - cdf[k];
  fraction = width > 0.0f ? std::clamp((u - cdf[k]) / width, 0.0f, 1.0f) : 0.5f;
  return k;
}

void build_cdf(const float* f, int n, float* cdf, float sum) {
  cdf[0] = 0.0f;
  double running = 0.0;
  for (int i = 0; i < n; ++i) {
    running += f[i];
    cdf[i + 1] = sum > 0.0f ? float(running / sum) : float(i + 1) / float(n);
  }
  cdf[n] = 1.0f;
}

Vec3 direction_of(float u, float v, float& sin_theta) {
  const float theta = kPi * v, phi = kTwoPi * u;
  sin_theta = std::sin(theta);
  return {sin_theta * std::cos(phi), sin_theta * std::sin(phi), std::cos(theta)};
}

}  // namespace

WorldMap::WorldMap(int width, const std::function<Rgb(Vec3)>& radiance) {
  width_ = std::max(width, 2);
  height_ = std::max(width_ / 2, 1);
  func_.assign(size_t(width_) * size_t(height_), 0.0f);
  // A cell's value is the largest luminance at its four corners, which neighbouring cells share
  // (one world evaluation per cell; the poles once). The centre alone would give a cell that a
  // sun only partly covers the sky's small density, and its rare samples of the sun enormous
  // weights; a disc wider than a cell's diagonal (sqrt(2) cells: 0.5 degrees at the default
  // 1024) always covers a corner, and an image world's bilinear texels reach the corners around
  // them. (The centre as a fifth point doubled the evaluations, the map's whole cost: 1.9-2.5 s
  // per render of the textured Fig. 2a.)
  auto luminance_at = [&](float u, float v) {
    float s;
    const float y = radiance(direction_of(u, v, s)).luminance();
    return std::isfinite(y) && y > 0.0f ? y : 0.0f;
  };
  const size_t columns = size_t(width_);  // corner column width_ is column 0 (phi = 2 pi)
  std::vector<float> corners(columns * size_t(height_ + 1));
  const float north = luminance_at(0.0f, 0.0f), south = luminance_at(0.0f, 1.0f);  // one direction each
  std::fill_n(corners.begin(), columns, north);
  std::fill_n(corners.begin() + std::ptrdiff_t(columns * size_t(height_)), columns, south);
  tbb::parallel_for(1, height_, [&](int row) {
    for (int col = 0; col < width_; ++col) {
      corners[size_t(row) * columns + size_t(col)] = luminance_at(float(col) / float(width_), float(row) / float(height_));
    }
  });
  tbb::parallel_for(0, height_, [&](int row) {
    const float sin_theta = std::sin(kPi * (float(row) + 0.5f) / float(height_));
    const float* top = &corners[size_t(row) * columns];
    const float* bottom = top + columns;
    for (int col = 0; col < width_; ++col) {
      const size_t next = size_t(col + 1 == width_ ? 0 : col + 1);
      const float y = std::max({top[col], top[next], bottom[col], bottom[next]});
      func_[size_t(row) * size_t(width_) + size_t(col)] = y * sin_theta;
    }
  });
  build_distribution();
}

WorldMap::WorldMap(int width, std::vector<float> cells) {
  width_ = std::max(width, 2);
  height_ = std::max(width_ / 2, 1);
  if (width != width_ || cells.size() != size_t(width_) * size_t(height_)) {
    throw std::invalid_argument("world map: " + std::to_string(cells.size()) + " cells for a map " +
                                std::to_string(width) + " wide (width x width / 2 expected, width >= 2)");
  }
  for (float c : cells) {
    if (!(std::isfinite(c) && c >= 0.0f)) throw std::invalid_argument("world map: a cell is negative or not finite");
  }
  func_ = std::move(cells);
  build_distribution();
}

void WorldMap::build_distribution() {
  conditional_cdf_.assign(size_t(height_) * size_t(width_ + 1), 0.0f);
  row_sum_.assign(size_t(height_), 0.0f);
  double total = 0.0;
  for (int row = 0; row < height_; ++row) {
    const float* f = &func_[size_t(row) * size_t(width_)];
    double sum = 0.0;
    for (int col = 0; col < width_; ++col) sum += f[col];
    row_sum_[size_t(row)] = float(sum);
    build_cdf(f, width_, &conditional_cdf_[size_t(row) * size_t(width_ + 1)], float(sum));
    total += sum;
  }
  total_ = float(total);
  marginal_cdf_.assign(size_t(height_ + 1), 0.0f);
  build_cdf(row_sum_.data(), height_, marginal_cdf_.data(), total_);
  integral_ = float(total / (double(width_) * double(height_)));
}

float WorldMap::mean_luminance() const {
  // int L dw = int int L sin(theta) 2 pi^2 du dv = 2 pi^2 integral; the mean divides by 4 pi.
  return 0.5f * kPi * integral_;
}

bool WorldMap::sample(Vec2 u, Vec3& direction, float& pdf) const {
  if (empty()) return false;
  float fv, fu;
  const int row = find_interval(marginal_cdf_.data(), height_, u.y, fv);
  if (!(row_sum_[size_t(row)] > 0.0f)) return false;
  const int col = find_interval(&conditional_cdf_[size_t(row) * size_t(width_ + 1)], width_, u.x, fu);
  const float value = func_[size_t(row) * size_t(width_) + size_t(col)];
  if (!(value > 0.0f)) return false;
  float sin_theta;
  direction = direction_of((float(col) + fu) / float(width_), (float(row) + fv) / float(height_), sin_theta);
  if (!(sin_theta > 0.0f)) return false;
  pdf = value / integral_ / (2.0f * kPi * kPi * sin_theta);
  return pdf > 0.0f && std::isfinite(pdf);
}

float WorldMap::pdf(Vec3 d) const {
  if (empty()) return 0.0f;
  const float len = length(d);
  if (!(len > 0.0f)) return 0.0f;
  const float z = std::clamp(d.z / len, -1.0f, 1.0f);
  const float theta = std::acos(z);
  const float sin_theta = std::sin(theta);
  if (!(sin_theta > 0.0f)) return 0.0f;
  float phi = std::atan2(d.y, d.x);
  if (phi < 0.0f) phi += kTwoPi;
  const int row = std::min(height_ - 1, int(theta / kPi * float(height_)));
  const int col = std::min(width_ - 1, int(phi / kTwoPi * float(width_)));
  return func_[size_t(row) * size_t(width_) + size_t(col)] / integral_ / (2.0f * kPi * kPi * sin_theta);
}

namespace {

struct KeptWorldMaps {
  std::mutex mutex;
  std::deque<std::pair<uint64_t, std::shared_ptr<const WorldMap>>> maps;  // most recent first
  std::atomic<uint64_t> built{0};
};

KeptWorldMaps& kept_world_maps() {
  static KeptWorldMaps* kept = new KeptWorldMaps;  // never destroyed: renders may still run at exit
  return *kept;
}

}  // namespace

std::shared_ptr<const WorldMap> shared_world_map(uint64_t key, int width, const std::function<Rgb(Vec3)>& radiance) {
  KeptWorldMaps& kept = kept_world_maps();
  {
    std::lock_guard<std::mutex> lock(kept.mutex);
    for (auto it = kept.maps.begin(); it != kept.maps.end(); ++it) {
      if (it->first != key) continue;
      auto entry = *it;
      kept.maps.erase(it);
      kept.maps.push_front(entry);
      return entry.second;
    }
  }
  // Built outside the lock (it evaluates the world in parallel); two renders asking at once each
  // build it, the later one is kept.
  auto map = std::make_shared<const WorldMap>(width, radiance);
  kept.built.fetch_add(1);
  std::lock_guard<std::mutex> lock(kept.mutex);
  kept.maps.emplace_front(key, map);
  while (kept.maps.size() > kKeptWorldMaps) kept.maps.pop_back();
  return map;
}

void keep_world_map(uint64_t key, std::shared_ptr<const WorldMap> map) {
  KeptWorldMaps& kept = kept_world_maps();
  std::lock_guard<std::mutex> lock(kept.mutex);
  for (auto it = kept.maps.begin(); it != kept.maps.end(); ++it) {
    if (it->first == key) {
      kept.maps.erase(it);
      break;
    }
  }
  kept.maps.emplace_front(key, std::move(map));
  while (kept.maps.size() > kKeptWorldMaps) kept.maps.pop_back();
}

uint64_t world_maps_built() { return kept_world_maps().built.load(); }

}  // namespace morpho
