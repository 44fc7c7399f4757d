// Blender's Voronoi texture, the algorithm of Cycles 3.4 (kernel/svm/voronoi.h, after Inigo
// Quilez's smooth Voronoi and distance to edge): feature points jittered in each unit cell by the
// lookup3 hash, F1 / F2 / Smooth F1 / distance to edge / n-sphere radius, in 1-4 dimensions and
// four distance metrics.
#pragma once

#include "base/math.h"

namespace morpho::voronoi {

enum Feature { kF1, kF2, kSmoothF1, kDistanceToEdge, kNSphereRadius };
enum Metric { kEuclidean, kManhattan, kChebychev, kMinkowski };

struct Result {
  float distance = 0.0f;
  Vec3 color;
  float position[4] = {0, 0, 0, 0};  // the feature point (unscaled cell coordinates)
  float radius = 0.0f;
};

// `p` has `dimensions` coordinates, already multiplied by the node's Scale; smoothness is the
// node's value / 2 clamped to [0, 0.5] and randomness clamped to [0, 1], as the node passes them.
Result evaluate(int dimensions, const float* p, Feature feature, Metric metric, float smoothness, float exponent,
                float randomness);

}  // namespace morpho::voronoi
