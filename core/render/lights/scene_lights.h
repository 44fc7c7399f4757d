// Every light the path integrator can sample, in one power-proportional alias table (pbrt-v4's
// PowerLightSampler; Cycles 3.4 keeps one CDF over emissive triangles and lamps): Blender's
// lamps, the world, and the triangles of meshes whose material emits (an Emission shader on a
// mesh is a light to sample, not only to hit). Next-event estimation picks one light per vertex
// in O(1); a BSDF ray that hits a light asks for the density the picker would have had (MIS).
// Built once per render, read-only while rendering.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "render/lights/alias_table.h"
#include "render/lights/lamp.h"
#include "render/lights/world_map.h"
#include "render/scene.h"

namespace morpho {

enum class LightKind : uint8_t { Lamp, World, Triangle };

// One triangle of an emissive mesh, in world space; emits from both sides (as in Cycles).
struct EmissiveTriangle {
  Vec3 p0, e1, e2;  // p = p0 + b1 e1 + b2 e2
  Vec3 n;           // unit geometric normal
  float area = 0.0f;
  const Material* material = nullptr;
  uint32_t instance = 0, triangle = 0;  // where it lies (a node-driven emission is evaluated there)
  bool moves = false;                   // its instance or mesh moves over the shutter
};

struct LightChoice {
  LightKind kind = LightKind::Lamp;
  uint32_t index = 0;  // lamp index, or triangle index; 0 for the world
  float pmf = 0.0f;    // probability of picking this light
  LampSample sample;   // wi, distance, pdf (solid angle, without pmf), emission, delta
  const Material* material = nullptr;  // triangles: whose emission it is
  float b1 = 0.0f, b2 = 0.0f;          // triangles: the point's barycentrics (Embree's u, v)
};

// The world's importance map as SceneLights builds it for a world_map_resolution-wide map, and
// its key (shared_world_map: the map of an earlier render while nothing it is made from
// changed); null where the world does not vary (no program) or the resolution is 0. `scene`
// must be prepared (its camera is the origin). A farm's export builds it once for its tiles.
std::shared_ptr<const WorldMap> scene_world_map(const Scene& scene, int world_map_resolution, uint64_t* key = nullptr);

class SceneLights {
 public:
  // world_lighting false leaves the world out (it still shows where rays escape). A world that
  // varies (a node program) is importance-sampled through a world_map_resolution-wide map (0:
  // not light-sampled, reached by BSDF sampling only, as Cycles' world Sampling > None).
  SceneLights(const Scene& scene, bool world_lighting, int world_map_resolution = 1024);

  bool empty() const { return table_.empty(); }
  size_t triangle_count() const { return triangles_.size(); }
  // A triangle light where it is at the frame's placement (its power, for picking, uses this).
  const EmissiveTriangle& triangle(uint32_t i) const { return triangles_[i]; }
  // A triangle light where it is at `time` within the shutter (motion blur): a moving emitter is
  // sampled, and its density evaluated, where the path's rays meet it.
  EmissiveTriangle triangle_at(uint32_t i, float time) const;

  // One light for the point p (u_select) and a point on it (u), lights at shutter time `time`;
  // false if nothing was sampled.
  bool sample(Vec3 p, float time, float u_select, Vec2 u, LightChoice& out) const;

  // Probability of picking each light, for MIS weights of BSDF rays that hit one.
  float lamp_pmf(uint32_t lamp) const { return lamp < lamp_source_.size() ? table_.pmf(lamp_source_[lamp]) : 0.0f; }
  float world_pmf() const { return world_source_ == kNone ? 0.0f : table_.pmf(world_source_); }
  // The triangle light of (instance, triangle), or kNone when it is not one.
  uint32_t triangle_light(uint32_t instance, uint32_t triangle) const;
  float triangle_pmf(uint32_t light) const { return table_.pmf(triangle_source_[light]); }
  // Solid angle density of sampling point q (normal n) of a triangle light from p (without pmf).
  static float triangle_pdf(const EmissiveTriangle& t, Vec3 p, Vec3 q);
  // Solid-angle density of world light samples towards `direction` (without pmf): the world
  // map's, or uniform directions over the sphere.
  float world_pdf(Vec3 direction) const {
    return world_map_->empty() ? 1.0f / (4.0f * kPi) : world_map_->pdf(direction);
  }
  const WorldMap& world_map() const { return *world_map_; }

  static constexpr uint32_t kNone = 0xffffffffu;

 private:
  const Scene& scene_;
  std::vector<EmissiveTriangle> triangles_;
  std::vector<uint32_t> triangle_source_;  // triangle light -> table entry
  // Per instance: triangle -> triangle light (empty for instances without emissive materials).
  std::vector<std::vector<uint32_t>> instance_triangles_;
  std::vector<uint32_t> lamp_source_;  // lamp -> table entry (kNone: does not emit)
  uint32_t world_source_ = kNone;
  std::vector<LightKind> source_kind_;
  std::vector<uint32_t> source_index_;
  AliasTable table_;
  std::shared_ptr<const WorldMap> world_map_;  // never null (an empty map: none); shared_world_map
};

}  // namespace morpho
