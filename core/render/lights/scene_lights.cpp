#include "render/lights/scene_lights.h"

#include <cmath>
#include <limits>
#include <span>

#include "base/content_hash.h"
#include "render/sampling.h"
#include "shading/hit_context.h"

namespace morpho {
namespace {

float mean(Rgb c) { return (c.r + c.g + c.b) / 3.0f; }

// The RGB form's mean emitted radiance of a material (its spectral emission by its luminance).
float emission_mean(const Material& m) {
  float e = mean(m.emission_rgb);
  if (m.emission_spectral.spectral()) e += m.emission_spectral.scale;  // spectra are normalised to Y = 1
  return e;
}

Vec3 uniform_sphere(Vec2 u) {
  const float z = 1.0f - 2.0f * u.x;
  const float r = std::sqrt(std::max(0.0f, 1.0f - z * z));
  const float phi = kTwoPi * u.y;
  return {r * std::cos(phi), r * std::sin(phi), z};
}

// Everything a world's radiance towards a direction depends on (world_rgb_towards): its program
// (with its images' versions) and radiance slot, the origin, and the camera (texture footprints,
// camera coordinates); and the map's width.
uint64_t world_map_key(const Scene& scene, Vec3 origin, int width) {
  ContentHash h;
  h.add(width).add(scene.world_program()->content_hash()).add(scene.world_radiance_slot());
  h.add(origin.x).add(origin.y).add(origin.z).add(scene.has_camera());
  if (const auto& camera = scene.camera_desc()) {
    auto transform = [&](const Transform& t) { h.bytes(t.m, sizeof t.m); };
    h.add(camera->projection);
    transform(camera->world_from_camera);
    h.add(camera->lens_mm).add(camera->sensor_width_mm).add(camera->sensor_height_mm).add(camera->sensor_fit);
    h.add(camera->ortho_scale).add(camera->shift_x).add(camera->shift_y).add(camera->clip_start).add(camera->clip_end);
    h.add(camera->resolution_x).add(camera->resolution_y).add(camera->resolution_percentage);
    h.add(camera->pixel_aspect_x).add(camera->pixel_aspect_y);
    const PanoramaDesc& p = camera->panorama;
    h.add(p.type).add(p.fisheye_fov).add(p.fisheye_lens_mm).add(p.latitude_min).add(p.latitude_max);
    h.add(p.longitude_min).add(p.longitude_max).add(std::span<const float>(p.polynomial));
    const DepthOfField& dof = camera->dof;
    h.add(dof.enabled).add(dof.focus_distance).add(dof.fstop).add(dof.blades).add(dof.rotation).add(dof.ratio);
    h.add(camera->motion.size());
    for (const Transform& t : camera->motion) transform(t);
    h.add(std::span<const float>(camera->shutter_curve)).add(camera->motion_pass.size());
    for (const Transform& t : camera->motion_pass) transform(t);
  }
  return h.value();
}

}  // namespace

std::shared_ptr<const WorldMap> scene_world_map(const Scene& scene, int world_map_resolution, uint64_t* key) {
  if (scene.world_program() == nullptr || world_map_resolution <= 0) return nullptr;
  const Vec3 origin = scene.has_camera() ? scene.camera().position() : Vec3();
  const uint64_t k = world_map_key(scene, origin, world_map_resolution);
  if (key) *key = k;
  return shared_world_map(k, world_map_resolution, [&](Vec3 d) { return world_rgb_towards(scene, origin, d, false); });
}

SceneLights::SceneLights(const Scene& scene, bool world_lighting, int world_map_resolution)
    : scene_(scene), world_map_(std::make_shared<const WorldMap>()) {
  std::vector<float> power;
  const Vec3 extent = scene.bounds_max() - scene.bounds_min();
  const float radius = std::max(0.5f * length(extent), 1e-3f);

  const std::vector<Light>& lamps = scene.lights();
  lamp_source_.assign(lamps.size(), kNone);
  for (size_t l = 0; l < lamps.size(); ++l) {
    const float p = lamp_power(lamps[l], radius);
    if (!(p > 0.0f) || !std::isfinite(p)) continue;  // zero area or power: Scene::warnings() says so
    lamp_source_[l] = uint32_t(power.size());
    source_kind_.push_back(LightKind::Lamp);
    source_index_.push_back(uint32_t(l));
    power.push_back(p);
  }

  // A uniform world is reached by BSDF sampling alone, as in Cycles (scene/light.cpp: background
  // MIS is disabled when the world shader does not vary and there are no portals): for a constant
  // radiance the BSDF's own density is the better one, and every light sample goes to the lamps
  // and emitters. In an interior lit through a window the world's light samples mostly hit walls
  // (bench/gi.py: with them Morpho needed 1.1-1.3x Cycles' time to its error). A world that
  // varies (a world program: HDR, sky gradient) is a light source, as Cycles' background light
  // with MIS is, sampled by its luminance (world_map.h).
  const bool uniform_world = scene.world_program() == nullptr;
  float world_mean = mean(scene.world_radiance());
  if (world_lighting && !uniform_world && world_map_resolution > 0) {
    // A varying world: sampled by its own radiance (world_map.h). Its mean for the selection
    // comes from the map, whose grid resolves a sun the coarse mean of Scene::world_radiance()
    // may miss.
    // The map of an earlier render is reused while nothing it is made from has changed.
    world_map_ = scene_world_map(scene, world_map_resolution);
    world_mean = world_map_->mean_luminance();
  }
  if (world_lighting && world_mean > 0.0f && !uniform_world && world_map_resolution > 0) {
    world_source_ = uint32_t(power.size());
    source_kind_.push_back(LightKind::World);
    source_index_.push_back(0);
    // Selected as the sun is, by the flux it brings onto the scene's cross-section pi R^2: a
    // surface facing a uniform world receives pi L, one facing the sun E (the sun's power is
    // pi R^2 E). pbrt-v4's UniformInfiniteLight::Phi (4 pi^2 R^2 L, the flux into the whole
    // bounding sphere) picked the world 4x as often: in an interior lit through a window, 72 % of
    // the light samples went to a sky that is mostly behind walls, 28 % to the sun whose patch
    // lights the room (bench/gi.py: Morpho needed 1.28x Cycles' time to its error there).
    power.push_back(kPi * kPi * radius * radius * world_mean);
  }

  const std::vector<PreparedInstance>& instances = scene.instances();
  instance_triangles_.resize(instances.size());
  for (size_t i = 0; i < instances.size(); ++i) {
    const PreparedInstance& inst = instances[i];
    if (!inst.mesh) continue;
    bool emissive = false;
    for (const Material* m : inst.slot_materials) emissive |= m->emissive();
    if (!emissive) continue;
    std::vector<uint32_t>& map = instance_triangles_[i];
    map.assign(inst.mesh->num_triangles(), kNone);
    for (uint32_t t = 0; t < inst.mesh->num_triangles(); ++t) {
      const Material* m = inst.material(inst.mesh->material_slot(t));
      const float e = emission_mean(*m);
      if (!(e > 0.0f)) continue;
      Vec3 p0, p1, p2;
      inst.mesh->triangle_vertices(t, p0, p1, p2);
      p0 = inst.world_from_object.point(p0);
      p1 = inst.world_from_object.point(p1);
      p2 = inst.world_from_object.point(p2);
      const Vec3 c = cross(p1 - p0, p2 - p0);
      const float area = 0.5f * length(c);
      if (!(area > 0.0f) || !std::isfinite(area)) continue;  // degenerate: not hit, not a light
      map[t] = uint32_t(triangles_.size());
      triangles_.push_back({p0, p1 - p0, p2 - p0, normalize(c), area, m, uint32_t(i), t, inst.moves()});
      triangle_source_.push_back(uint32_t(power.size()));
      source_kind_.push_back(LightKind::Triangle);
      source_index_.push_back(map[t]);
      power.push_back(2.0f * kPi * area * e);  // both sides
    }
  }
  table_ = AliasTable(power);
}

EmissiveTriangle SceneLights::triangle_at(uint32_t i, float time) const {
  EmissiveTriangle t = triangles_[i];
  if (!t.moves) return t;
  const TriangleAtTime moved = scene_.instances()[t.instance].triangle_at(t.triangle, time);
  const Vec3 c = cross(moved.p1 - moved.p0, moved.p2 - moved.p0);
  const float area = 0.5f * length(c);
  // Degenerate at this time (collapsing deformation): no light from it now.
  t.area = area > 0.0f && std::isfinite(area) ? area : 0.0f;
  t.p0 = moved.p0;
  t.e1 = moved.p1 - moved.p0;
  t.e2 = moved.p2 - moved.p0;
  t.n = t.area > 0.0f ? normalize(c) : t.n;
  return t;
}

uint32_t SceneLights::triangle_light(uint32_t instance, uint32_t triangle) const {
  if (instance >= instance_triangles_.size()) return kNone;
  const std::vector<uint32_t>& map = instance_triangles_[instance];
  return triangle < map.size() ? map[triangle] : kNone;
}

float SceneLights::triangle_pdf(const EmissiveTriangle& t, Vec3 p, Vec3 q) {
  if (!(t.area > 0.0f)) return 0.0f;
  const Vec3 d = q - p;
  const float dist2 = dot(d, d);
  const float cos_light = std::abs(dot(t.n, d)) / std::sqrt(dist2);
  return cos_light > 0.0f ? dist2 / (t.area * cos_light) : 0.0f;
}

bool SceneLights::sample(Vec3 p, float time, float u_select, Vec2 u, LightChoice& out) const {
  if (table_.empty()) return false;
  const uint32_t source = table_.sample(u_select, out.pmf);
  out.kind = source_kind_[source];
  out.index = source_index_[source];
  out.material = nullptr;
  switch (out.kind) {
    case LightKind::Lamp:
      return sample_lamp(scene_.lights()[out.index], p, u, out.sample);
    case LightKind::World:
      if (!world_map_->empty()) {
        if (!world_map_->sample(u, out.sample.wi, out.sample.pdf)) return false;
      } else {
        out.sample.wi = uniform_sphere(u);
        out.sample.pdf = 1.0f / (4.0f * kPi);
      }
      out.sample.distance = std::numeric_limits<float>::infinity();
      out.sample.emission = 1.0f;
      out.sample.delta = false;
      return true;
    case LightKind::Triangle: {
      const EmissiveTriangle t = triangle_at(out.index, time);
      const float su = std::sqrt(u.x);
      out.b1 = su * (1.0f - u.y);
      out.b2 = su * u.y;
      const Vec3 q = t.p0 + t.e1 * out.b1 + t.e2 * out.b2;
      Vec3 wi = q - p;
      const float dist = length(wi);
      if (!(dist > 0.0f)) return false;
      wi = wi / dist;
      out.sample.wi = wi;
      out.sample.distance = dist;
      out.sample.pdf = triangle_pdf(t, p, q);
      out.sample.emission = 1.0f;
      out.sample.delta = false;
      out.material = t.material;
      return out.sample.pdf > 0.0f;
    }
  }
  return false;
}

}  // namespace morpho
