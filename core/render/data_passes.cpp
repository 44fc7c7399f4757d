#include "render/data_passes.h"

#include <algorithm>
#include <cmath>

#include "render/cryptomatte.h"

namespace morpho {
namespace {

// a * b for affine row-major transforms (b applied first).
Transform affine_product(const Transform& a, const Transform& b) {
  Transform out;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 4; ++c) {
      out.m[r][c] = a.m[r][0] * b.m[0][c] + a.m[r][1] * b.m[1][c] + a.m[r][2] * b.m[2][c] + (c == 3 ? a.m[r][3] : 0.0f);
    }
  }
  return out;
}

float safe_sqrt(float x) { return std::sqrt(std::max(x, 0.0f)); }

// Cycles' ensure_valid_reflection (kernel/closure/bsdf_util.h, 3.x), applied to every BSDF's
// normal: when the mirror direction of I about the shading normal N dips below the threshold
// t = min(0.9 (Ng . I), 0.01) above the true surface, N is rotated towards Ng in the plane of N
// and Ng until (R . Ng) = t. With N' = x X + z Ng (X: N's part orthogonal to Ng), solving
// 2 (N' . I) (N' . Ng) - (I . Ng) = t for z^2 gives z^2 = (c +- b) / (2a), a = Ix^2 + Iz^2,
// b = sqrt(Ix^2 (a - t^2)), c = Iz t + a; the solution whose reflection stays above the surface
// (the shallower of two) is taken, Ng when neither is valid.
Vec3 normal_with_valid_reflection(Vec3 ng, Vec3 i, Vec3 n) {
  const Vec3 r = n * (2.0f * dot(n, i)) - i;
  const float t = std::min(0.9f * dot(ng, i), 0.01f);
  if (dot(ng, r) >= t) return n;
  const Vec3 x = normalize(n - ng * dot(n, ng));
  const float ix = dot(i, x), iz = dot(i, ng);
  const float ix2 = ix * ix, iz2 = iz * iz;
  const float a = ix2 + iz2;
  const float b = safe_sqrt(ix2 * (a - t * t));
  const float c = iz * t + a;
  const float fac = 0.5f / a;
  const float z1 = fac * (b + c), z2 = fac * (c - b);
  bool valid1 = z1 > 1e-5f && z1 <= 1.0f + 1e-5f;
  bool valid2 = z2 > 1e-5f && z2 <= 1.0f + 1e-5f;
  Vec2 chosen;  // (x, z) in the (X, Ng) plane
  if (valid1 && valid2) {
    const Vec2 n1{safe_sqrt(1.0f - z1), safe_sqrt(z1)}, n2{safe_sqrt(1.0f - z2), safe_sqrt(z2)};
    const float r1 = 2.0f * (n1.x * ix + n1.y * iz) * n1.y - iz;
    const float r2 = 2.0f * (n2.x * ix + n2.y * iz) * n2.y - iz;
    valid1 = r1 >= 1e-5f;
    valid2 = r2 >= 1e-5f;
    if (valid1 && valid2) chosen = r1 < r2 ? n1 : n2;
    else chosen = r1 > r2 ? n1 : n2;
  } else if (valid1 || valid2) {
    const float z = valid1 ? z1 : z2;
    chosen = {safe_sqrt(1.0f - z), safe_sqrt(z)};
  } else {
    return ng;
  }
  return x * chosen.x + ng * chosen.y;
}

// The Normal pass from the integrator's normals of the camera hit (camera_hit_normals.h), where
// they give the floats of the data passes' own computation below; false where they might not.
// h.n is the data passes' shading normal bit for bit up to its side (the same normal matrix times
// the same interpolated corner normal, or times the object-space face normal on a mesh without
// normals, normalised the same way: surface_point.cpp). h.ng, the world edges' cross product, is
// the data passes' Ng (the normal matrix times the object edges' cross product) to rounding only,
// and Ng decides two things: the side (the sign of Ng . I) and Cycles' bend (R . Ng against t).
// Where the mesh has no normals the data passes' Ng is n itself, so both are exact. Otherwise each
// decision is taken with h.ng only where it clears its threshold by kDecisionMargin, far more than
// the two Ngs' rounding apart (a few ulps for any triangle Embree hits, unless a sliver's cross
// product loses most of its digits); nearer the threshold the caller recomputes its own Ng.
// One case differs by design: a shading normal that is not finite (a normal matrix or face normal
// beyond float range) is replaced by the point's Ng, where the data passes alone wrote it as it
// was into the pass.
constexpr float kDecisionMargin = 1e-4f;

bool normal_from_camera_hit(const CameraHitNormals& h, Vec3 i, bool smooth, bool has_bsdf, Vec3& normal) {
  Vec3 n = h.n;
  // The hit set-up turns a mirrored instance's Ng back to the mesh's outside
  // (PreparedInstance::mirrored), so h.n is on the side the data passes' own Ng gives it.
  Vec3 ng = smooth ? h.ng : n;
  const float side = dot(ng, i);
  if (!(std::abs(side) > (smooth ? kDecisionMargin : 0.0f))) return false;  // grazing (or 0: which side is the own Ng's)
  if (side < 0.0f) {
    ng = -ng;
    n = -n;
  }
  if (!has_bsdf || !smooth) {
    normal = has_bsdf ? normal_with_valid_reflection(ng, i, n) : n;
    return true;
  }
  // normal_with_valid_reflection's test: where the mirror direction clears t by the margin, the
  // own Ng keeps n too.
  const Vec3 r = n * (2.0f * dot(n, i)) - i;
  const float t = std::min(0.9f * dot(ng, i), 0.01f);
  if (!(dot(ng, r) >= t + kDecisionMargin)) return false;
  normal = n;
  return true;
}

}  // namespace

DataPasses::DataPasses(const Scene& scene, const PassSettings& settings) : scene_(scene), mist_(settings.mist) {
  const auto has = [&](PassKind k) { return settings.has(k); };
  centre_needs_ = {has(PassKind::Depth) || has(PassKind::Position), false, false,
                   has(PassKind::ObjectIndex) || has(PassKind::MaterialIndex)};
  sample_needs_ = {has(PassKind::Mist), has(PassKind::Normal), has(PassKind::UV),
                   has(PassKind::CryptoObject) || has(PassKind::CryptoMaterial) || has(PassKind::CryptoAsset),
                   has(PassKind::Vector)};
  const Camera& camera = scene.camera();
  camera_position_ = camera.position();
  camera_forward_ = camera.forward();
  orthographic_ = camera.orthographic();
  if (sample_needs_.motion) {
    // Cycles' perspective_pre / _post: the frame's world-to-camera with this frame's projection.
    CameraDesc frame = camera.desc();
    frame.motion.clear();
    frame.shutter_curve.clear();
    const std::vector<Transform>& keys = camera.desc().motion_pass;
    camera_moves_ = keys.size() == 2 && camera.desc().projection != Projection::Panoramic;
    frame.world_from_camera = keys.size() == 2 ? keys[0] : camera.desc().world_from_camera;
    camera_pre_ = std::make_unique<Camera>(frame);
    frame.world_from_camera = keys.size() == 2 ? keys[1] : camera.desc().world_from_camera;
    camera_post_ = std::make_unique<Camera>(frame);
  }

  const std::vector<InstanceDesc>& descs = scene.instance_descs();
  const std::vector<PreparedInstance>& prepared = scene.instances();
  instances_.resize(prepared.size());
  bool any_object_index = false, any_material_index = false;
  for (size_t i = 0; i < prepared.size(); ++i) {
    if (!scene.instance_live(i)) continue;  // a removed instance's id (never hit): no names
    const InstanceDesc& desc = descs[i];
    const std::string& asset = desc.asset_name.empty() ? desc.name : desc.asset_name;
    InstanceData& data = instances_[i];
    data.crypto_object = cryptomatte_id(desc.name);
    data.crypto_asset = cryptomatte_id(asset);
    object_names_.push_back(desc.name);
    asset_names_.push_back(asset);
    if (desc.motion_pass.size() == 2) {
      data.pre_from_now = affine_product(desc.motion_pass[0], prepared[i].object_from_world);
      data.post_from_now = affine_product(desc.motion_pass[1], prepared[i].object_from_world);
      data.moves = true;
    }
    any_object_index |= desc.object_id != 0;
    for (const Material* m : prepared[i].slot_materials) {
      data.slots.push_back({cryptomatte_id(m->name), float(m->pass_index), m->has_lobes || m->has_delta});
      material_names_.push_back(m->name);
      any_material_index |= m->pass_index != 0;
    }
  }
  bool any_moves = camera_moves_;
  for (const InstanceData& data : instances_) any_moves |= data.moves;
  frame_moves_ = sample_needs_.motion && any_moves && camera.desc().projection != Projection::Panoramic;
  if (settings.has(PassKind::ObjectIndex) && !any_object_index) {
    warnings_.push_back("the Object Index pass is 0 everywhere: every object has Pass Index 0 (Object Properties > "
                        "Relations > Pass Index)");
  }
  if (settings.has(PassKind::MaterialIndex) && !any_material_index) {
    warnings_.push_back("the Material Index pass is 0 everywhere: every material has Pass Index 0 (Material "
                        "Properties > Settings > Pass Index)");
  }
}

Vec2 DataPasses::raster(const Camera& camera, Vec3 p) const {
  const Vec3 ndc = camera.ndc_from_world(p);
  return {ndc.x * float(camera.width()), ndc.y * float(camera.height())};
}

namespace {

// evaluate()'s output: each pass's value written into the hit's PrimaryData.
struct PrimaryDataWriter {
  PrimaryData& d;
  void hit() { d.hit = true; }
  void ids(float object_index, float material_index, float object, float material, float asset) {
    d.object_index = object_index;
    d.material_index = material_index;
    d.crypto[0] = object;
    d.crypto[1] = material;
    d.crypto[2] = asset;
  }
  void position(Vec3 p, float depth, float mist) {
    d.position = p;
    d.depth = depth;
    d.mist = mist;
  }
  void normal(Vec3 n) { d.normal = n; }
  void frame_moves(bool moves) { d.frame_moves = moves; }
  void motion(const float (&m)[4]) { std::copy_n(m, 4, d.motion); }
  void uv(Vec3 uv) {
    d.uv = uv;
    d.has_uv = true;
  }
};

// add_sample()'s output: each pass's value added to the pixel's sums as PassFilm::add_sample
// added a PrimaryData's (the same floats in the same order: 1 - mist, the normal, UV where the
// mesh has the map, the motion (0 where nothing of this hit moves) and its weight where the frame
// moves); the Cryptomatte IDs for the film's ranks.
struct SampleDataAdder {
  SampleDataSums& sums;
  float (&crypto)[3];
  void hit() {}
  void ids(float, float, float object, float material, float asset) {
    crypto[0] = object;
    crypto[1] = material;
    crypto[2] = asset;
  }
  // A camera sample's position is asked for by Mist only, its normal by Normal only.
  void position(Vec3, float, float mist) { sums.mist += 1.0f - mist; }  // Cycles accumulates 1 - mist
  void normal(Vec3 n) {
    sums.normal[0] += n.x;
    sums.normal[1] += n.y;
    sums.normal[2] += n.z;
  }
  void frame_moves(bool moves) {
    if (moves) ++sums.vector_weight;
  }
  void motion(const float (&m)[4]) {
    for (int c = 0; c < 4; ++c) sums.motion[c] += m[c];
  }
  void uv(Vec3 uv) {
    sums.uv[0] += uv.x;
    sums.uv[1] += uv.y;
    sums.uv[2] += uv.z;
  }
};

}  // namespace

template <typename Out>
bool DataPasses::visit(const Ray& ray, const Hit& hit, bool centre, const CameraHitNormals* normals, Out& out) const {
  if (!hit.valid()) return false;
  // Only what the passes of this kind of ray need: the per-sample rays run at every sample (with
  // only light passes asked for, nothing: the film reads no data then).
  const Needs& needs = centre ? centre_needs_ : sample_needs_;
  if (!(needs.position || needs.normal || needs.uv || needs.ids || needs.motion)) return false;
  const PreparedInstance& inst = scene_.instances()[hit.instance];
  const InstanceData& data = instances_[hit.instance];
  // The integrator's normals where it shaded this hit from the rest pose (a moving instance's
  // point is at the ray's time; the data passes read the rest pose): it set the hit up, so the
  // triangle is not degenerate, and the sample rays' Mist reads the ray's point.
  const bool reads_triangle = needs.position || needs.normal;
  const bool shared = reads_triangle && normals && !centre && !inst.moves();
  Vec3 p0, p1, p2, ng_object;
  const auto own_triangle = [&] {
    inst.mesh->triangle_vertices(hit.triangle, p0, p1, p2);
    ng_object = cross(p1 - p0, p2 - p0);
  };
  if (reads_triangle && !shared) {
    own_triangle();
    if (!(dot(ng_object, ng_object) > 0.0f)) return false;  // degenerate: the integrator shades it as a miss too
  }
  const uint32_t slot = inst.mesh->material_slot(hit.triangle);
  const SlotData& material = data.slots[slot < data.slots.size() ? slot : 0];
  out.hit();
  if (needs.ids) out.ids(float(inst.object_id), material.pass_index, data.crypto_object, material.crypto_id, data.crypto_asset);
  if (needs.position) {
    // Position interpolates the world-space corners, as Cycles' triangle_point_from_uv; depth
    // and mist take the ray's point (equal to float precision).
    const float w = 1.0f - hit.u - hit.v;
    const Vec3 position = centre ? inst.world_from_object.point(p0 * w + p1 * hit.u + p2 * hit.v) : ray.origin + ray.direction * hit.t;
    const Vec3 offset = position - camera_position_;
    const float depth = dot(offset, camera_forward_);
    const float distance = orthographic_ ? std::abs(depth) : length(offset);
    const float inv_depth = mist_.depth > 0.0f ? 1.0f / mist_.depth : 0.0f;
    const float m = std::clamp((distance - mist_.start) * inv_depth, 0.0f, 1.0f);
    out.position(position, depth, mist_.falloff == 1.0f ? m : (mist_.falloff == 2.0f ? m * m : std::pow(m, mist_.falloff)));
  }
  if (needs.normal) {
    // Cycles' N: the interpolated normal, both it and Ng turned towards the viewer on a back
    // face. Through the normal matrix both keep their orientation under mirroring transforms.
    const Vec3 i = -normalize(ray.direction);
    Vec3 normal;
    if (!(shared && normal_from_camera_hit(*normals, i, inst.mesh->has_normals(), material.has_bsdf, normal))) {
      if (shared) own_triangle();
      Vec3 ng = normalize(inst.normal_to_world(ng_object));
      Vec3 n = ng;
      if (inst.mesh->has_normals()) {
        const Vec3 s = normalize(inst.normal_to_world(inst.mesh->shading_normal(hit.triangle, hit.u, hit.v, ng_object)));
        if (is_finite(s)) n = s;
      }
      if (dot(ng, i) < 0.0f) {
        ng = -ng;
        n = -n;
      }
      normal = material.has_bsdf ? normal_with_valid_reflection(ng, i, n) : n;
    }
    out.normal(normal);
  }
  const bool moves = !centre && frame_moves_;
  out.frame_moves(moves);
  if (moves) {
    float motion[4] = {0.0f, 0.0f, 0.0f, 0.0f};
    if ((camera_moves_ || data.moves) && scene_.camera().desc().projection != Projection::Panoramic) {
      // Perspective and orthographic cameras (Cycles' panoramic branch projects directions: not
      // written here, the pass stays 0); nothing moving between frames reads 0 without the
      // projections. The hit point at the ray's time, as Cycles' sd->P.
      const Vec3 p = ray.origin + ray.direction * hit.t;
      const Vec2 now = raster(scene_.camera(), p);
      const Vec2 pre = raster(*camera_pre_, data.pre_from_now.point(p));
      const Vec2 post = raster(*camera_post_, data.post_from_now.point(p));
      motion[0] = pre.x - now.x;
      motion[1] = pre.y - now.y;
      motion[2] = now.x - post.x;
      motion[3] = now.y - post.y;
    }
    out.motion(motion);
  }
  if (needs.uv && inst.mesh->arrays().corner_uvs) {
    const Vec2 uv = inst.mesh->uv(hit.triangle, hit.u, hit.v);
    out.uv({uv.x, uv.y, 1.0f});
  }
  return true;
}

PrimaryData DataPasses::evaluate(const Ray& ray, const Hit& hit, bool centre, const CameraHitNormals* normals) const {
  PrimaryData d;
  PrimaryDataWriter out{d};
  visit(ray, hit, centre, normals, out);
  return d;
}

bool DataPasses::add_sample(const Ray& ray, const Hit& hit, const CameraHitNormals* normals, SampleDataSums& sums,
                            float (&crypto)[3]) const {
  crypto[0] = crypto[1] = crypto[2] = 0.0f;
  SampleDataAdder out{sums, crypto};
  return visit(ray, hit, false, normals, out);
}

std::vector<CryptomatteManifest> DataPasses::manifests() const {
  // Unnamed instances (the Python API) still get an ID, but no manifest entry.
  auto named = [](std::vector<std::string> names) {
    std::erase(names, std::string());
    return names;
  };
  return {{PassKind::CryptoObject, cryptomatte_manifest(named(object_names_))},
          {PassKind::CryptoMaterial, cryptomatte_manifest(named(material_names_))},
          {PassKind::CryptoAsset, cryptomatte_manifest(named(asset_names_))}};
}

}  // namespace morpho
