// The data passes of one camera ray's primary hit, as Cycles 3.4 computes them
// (kernel/film/data_passes.h, kernel/camera/camera.h): geometry only, no shading, so they live
// beside the integrator rather than inside it.
//
//   Depth     - camera_z_depth: distance along the view axis (both projections).
//   Mist      - camera_distance (Euclidean from the camera; along the view axis for orthographic),
//               mapped by the world's mist start, depth and falloff exponent, clamped to [0, 1].
//   Position  - the world-space hit point.
//   Normal    - the shading normal facing the ray (flipped on back faces), bent as Cycles bends
//               every BSDF's normal so its mirror reflection stays above the surface
//               (ensure_valid_reflection); the plain shading normal for emission-only materials.
//   UV        - the render UV map (u, v, 1), or 0 without one.
//   IndexOB / IndexMA - Object > Relations > Pass Index / Material > Settings > Pass Index.
//   Vector    - primitive_motion_vector (kernel/geom/primitive.h): the hit point carried to the
//               previous and the next frame by its object's motion and projected by the camera
//               of that frame, in raster pixels (x right, y up): (pre - now, now - post).
//   Crypto*   - the Cryptomatte IDs of the object's name, its material's name and its asset's
//               (top-most parent's) name.
#pragma once

#include <string>
#include <vector>

#include <memory>

#include "geometry/embree_scene.h"
#include "render/camera.h"
#include "render/camera_hit_normals.h"
#include "render/passes.h"
#include "render/scene.h"

namespace morpho {

struct PrimaryData {
  bool hit = false;
  float depth = 0.0f;
  float mist = 1.0f;  // a miss is all mist
  Vec3 position;
  Vec3 normal;
  Vec3 uv;  // (u, v, 1) with a UV map
  float object_index = 0.0f, material_index = 0.0f;
  float crypto[3] = {0.0f, 0.0f, 0.0f};  // object, material, asset IDs (0: none)
  float motion[4] = {0.0f, 0.0f, 0.0f, 0.0f};  // Vector: towards the previous (x, y) and from the next frame
  // Whether the Vector pass of this frame can be other than 0 (something moves between frames):
  // the same for every hit of a frame, so a still frame's film skips the pass's writes (its sums
  // and hit counts stay 0 and it resolves to the same 0).
  bool frame_moves = false;
  bool has_uv = false;  // the hit's mesh has the render UV map (else UV stays 0: nothing to add)
};

// A pixel's camera samples' data passes summed where they are made (PassFilm::PixelSums): a
// sample's Mist, Normal, UV and Vector are added here by DataPasses::add_sample straight from
// its computation (no PrimaryData written and read back per sample); the film adds the sums to
// its buffers once per pixel.
struct SampleDataSums {
  uint32_t vector_weight = 0;  // the samples that hit where the frame moves (Cycles' pass_motion_weight)
  float mist = 0.0f;           // of 1 - mist, as Cycles accumulates it
  float normal[3] = {}, uv[3] = {}, motion[4] = {};
};

struct CryptomatteManifest {
  PassKind kind;         // CryptoObject, CryptoMaterial or CryptoAsset
  std::string manifest;  // the JSON of render/cryptomatte.h
};

class DataPasses {
 public:
  // Reads the prepared scene (instances, their materials for this render's mode).
  DataPasses(const Scene& scene, const PassSettings& settings);

  // centre: the pixel-centre ray (Depth, Position, indices); else a camera sample's ray (Mist,
  // Normal, UV, Cryptomatte). Fields no pass of that kind needs are left at their defaults.
  // normals: the integrator's for this hit (camera_hit_normals.h), or null: the data passes then
  // look the triangle up themselves.
  PrimaryData evaluate(const Ray& ray, const Hit& hit, bool centre, const CameraHitNormals* normals = nullptr) const;
  // A camera sample's ray: adds its Mist, Normal, UV and Vector to `sums` (the same floats the
  // film adds of evaluate(ray, hit, false, normals): each pass where it is asked for, UV only on
  // a mesh with the UV map, Vector only where the frame moves), and gives the Cryptomatte IDs
  // (0 where none is asked for). False for a miss (nothing added).
  bool add_sample(const Ray& ray, const Hit& hit, const CameraHitNormals* normals, SampleDataSums& sums, float (&crypto)[3]) const;
  // Whether a camera sample's evaluate() reads the triangle (Mist, Normal): the integrator's
  // CameraHitNormals spare that.
  bool reads_camera_hit() const { return sample_needs_.position || sample_needs_.normal; }
  // The manifest of each Cryptomatte type asked for: every object, material or asset in the scene.
  std::vector<CryptomatteManifest> manifests() const;
  // Problems that do not stop the render (index passes that are 0 everywhere).
  const std::vector<std::string>& warnings() const { return warnings_; }

 private:
  struct SlotData {
    float crypto_id = 0.0f;
    float pass_index = 0.0f;
    bool has_bsdf = true;
  };
  struct Needs {
    bool position = false;  // position, depth and mist
    bool normal = false, uv = false;
    bool ids = false;       // indices and Cryptomatte IDs
    bool motion = false;    // Vector
  };
  struct InstanceData {
    float crypto_object = 0.0f, crypto_asset = 0.0f;
    std::vector<SlotData> slots;
    // World space now -> world space at the previous / next frame (Cycles'
    // OBJECT_PASS_MOTION_PRE / _POST: the frame's world_from_object times object_from_world).
    Transform pre_from_now, post_from_now;
    bool moves = false;  // between frames (else its points move only with the camera)
  };
  // The raster position (pixels, x right, y up from the bottom left) of a world point.
  Vec2 raster(const Camera& camera, Vec3 p) const;
  // The passes of one hit, each handed to `out` as it is made (PrimaryData's writer for
  // evaluate, SampleDataSums' adder for add_sample): false for a miss or a degenerate triangle.
  template <typename Out>
  bool visit(const Ray& ray, const Hit& hit, bool centre, const CameraHitNormals* normals, Out& out) const;

  const Scene& scene_;
  MistSettings mist_;
  Needs centre_needs_, sample_needs_;
  Vec3 camera_position_, camera_forward_;
  bool orthographic_ = false;
  // The camera at the previous and the next frame (the current one's lens), for Vector.
  std::unique_ptr<Camera> camera_pre_, camera_post_;
  bool camera_moves_ = false;
  bool frame_moves_ = false;  // the Vector pass is asked for and the camera or an object moves
  std::vector<InstanceData> instances_;
  std::vector<std::string> object_names_, material_names_, asset_names_;
  std::vector<std::string> warnings_;
};

}  // namespace morpho
