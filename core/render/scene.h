// A renderable scene: meshes, their instances, materials, lights, world and camera, plus the
// acceleration structure built from them. Filled from plain data (the bindings), then prepared
// once before rendering.
//
// A prepared scene takes edits without being rebuilt (the viewport's incremental updates, as
// Cycles syncs only what the depsgraph tagged): moving an instance re-commits only the
// top-level BVH, replacing a mesh rebuilds that mesh's BVH, materials, lights, world and camera
// touch only themselves. Edits must not run while a render reads the scene (they throw
// BusyError then, see the contract below); the render session (render_session.h) pauses between
// waves for them.
#pragma once

#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "color/spectrum_dense.h"
#include "geometry/embree_scene.h"
#include "geometry/mesh.h"
#include "optics/refractive_index.h"
#include "optics/thin_film.h"
#include "render/camera.h"
#include "render/light.h"
#include "render/material.h"
#include "render/render_settings.h"

namespace morpho {

class Images;
class ShaderProgram;

struct InstanceDesc {
  uint32_t mesh = 0;
  Transform world_from_object;
  std::vector<int32_t> materials;  // material id per slot; -1 (or a missing slot) = default material
  int32_t object_id = 0;
  std::string name;        // the object's name, for messages and its Cryptomatte ID
  std::string asset_name;  // Cryptomatte Asset: the top-most parent's name (empty: the object's own)
  // Blender's Shadow Terminator > Geometry Offset (Cycles' default 0.1): how far shadow rays of
  // smooth-shaded triangles start towards the surface the normals describe (Hanika 2021).
  float terminator_offset = 0.1f;
  // Object motion blur: world_from_object at 2..129 times evenly spaced over the shutter (Cycles'
  // motion steps), or empty for an object that does not move.
  std::vector<Transform> motion;
  // The Vector pass (Cycles' motion pass, with motion blur off): world_from_object at the
  // previous and the next frame, or empty for an object that does not move between frames.
  std::vector<Transform> motion_pass;
};

struct WorldDesc {
  Rgb color{0.05f, 0.05f, 0.05f};
  float strength = 1.0f;
  std::optional<DenseSpectrum> spectrum;  // an SPD world: shape normalised to luminance 1, times strength
  // A world node tree (Environment Texture, gradients): radiance per direction from this
  // program's vector slot, instead of color * strength (shading/material_inputs.h).
  std::shared_ptr<const ShaderProgram> program;
  int32_t radiance_slot = -1;
};

// A hit's triangle where it was at the ray's time (motion blur): world-space corners, and the map
// from the mesh's object-space normals (rest pose) to world space at that time.
struct TriangleAtTime {
  Vec3 p0, p1, p2;            // world space
  Vec3 ng_object;             // rest-pose object-space geometric normal, unnormalised
  float normal_matrix[3][3];  // rest-pose object-space normals -> world
  Vec3 normal_to_world(Vec3 n) const {
    return {normal_matrix[0][0] * n.x + normal_matrix[0][1] * n.y + normal_matrix[0][2] * n.z,
            normal_matrix[1][0] * n.x + normal_matrix[1][1] * n.y + normal_matrix[1][2] * n.z,
            normal_matrix[2][0] * n.x + normal_matrix[2][1] * n.y + normal_matrix[2][2] * n.z};
  }
};

// An instance as the integrator needs it at a hit.
struct PreparedInstance {
  const TriangleMesh* mesh = nullptr;
  Transform world_from_object;
  Transform object_from_world;  // its inverse (Object texture coordinates)
  float normal_matrix[3][3];  // inverse transpose of the 3x3 part, for normals
  MotionTransform motion;     // empty for a static instance
  std::vector<const Material*> slot_materials;
  int32_t object_id = 0;
  float terminator_offset = 0.1f;
  // det(world_from_object) < 0 (a negative scale: Blender's mirrored objects). The world edges'
  // cross product is det(M) M^-T times the object edges', so it points into such a mesh; the hit
  // set-up turns it back, as Cycles flips Ng for SD_OBJECT_NEGATIVE_SCALE (kernel/geom/triangle.h),
  // so that the front side (glass entering or leaving, Backfacing) is the mesh's own. A moving
  // instance keeps its static transform's sign.
  bool mirrored = false;
  // A triangle's slot beyond the object's slots uses the last one, as Blender clamps it.
  const Material* material(uint32_t slot) const {
    return slot < slot_materials.size() ? slot_materials[slot] : slot_materials.back();
  }
  // World -> object for normals (Cycles' object_inverse_normal_transform, before normalising).
  Vec3 normal_to_object(Vec3 n) const { return world_from_object_transposed(n); }
  Vec3 world_from_object_transposed(Vec3 n) const {
    const auto& m = world_from_object.m;
    return {m[0][0] * n.x + m[1][0] * n.y + m[2][0] * n.z, m[0][1] * n.x + m[1][1] * n.y + m[2][1] * n.z,
            m[0][2] * n.x + m[1][2] * n.y + m[2][2] * n.z};
  }
  Vec3 normal_to_world(Vec3 n) const {
    return {normal_matrix[0][0] * n.x + normal_matrix[0][1] * n.y + normal_matrix[0][2] * n.z,
            normal_matrix[1][0] * n.x + normal_matrix[1][1] * n.y + normal_matrix[1][2] * n.z,
            normal_matrix[2][0] * n.x + normal_matrix[2][1] * n.y + normal_matrix[2][2] * n.z};
  }
  bool moves() const { return !motion.empty() || mesh->has_motion(); }
  // The triangle at `time` (a ray's time): the instance's motion-interpolated transform applied
  // to the mesh's motion-interpolated corners, as Embree traversed them. For a deforming mesh the
  // rest-pose normals are turned by the rotation taking the rest triangle's normal to the deformed
  // one's (the shading normals' twist about the face normal is not followed).
  // A static instance's triangle is inline (every path vertex's hit set-up calls it: no call,
  // the corners stay in registers); motion blur goes out of line.
  TriangleAtTime triangle_at(uint32_t triangle, float time) const {
    if (moves()) return moving_triangle_at(triangle, time);
    Vec3 r0, r1, r2;
    TriangleAtTime tri = rest_triangle(triangle, r0, r1, r2);
    tri.p0 = world_from_object.point(r0);
    tri.p1 = world_from_object.point(r1);
    tri.p2 = world_from_object.point(r2);
    return tri;
  }

 private:
  TriangleAtTime moving_triangle_at(uint32_t triangle, float time) const;
  // The rest pose's object-space corners r0..r2, and its geometric normal and normal matrix.
  TriangleAtTime rest_triangle(uint32_t triangle, Vec3& r0, Vec3& r1, Vec3& r2) const {
    TriangleAtTime tri;
    mesh->triangle_vertices(triangle, r0, r1, r2);
    tri.ng_object = cross(r1 - r0, r2 - r0);
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) tri.normal_matrix[i][j] = normal_matrix[i][j];
    return tri;
  }
};

// Concurrency contract: a Scene is locked while it renders. Between Scene::RenderScope's
// construction and destruction (render(), benchmark_rays, each restart and wave of a
// RenderSession) every edit (add_*, set_*, replace_*, update_*, remove_*) and a second
// RenderScope throw BusyError at once, from any thread (a progress callback included); edits from
// several threads while nothing renders are serialised. Nothing waits, so nothing deadlocks: a
// RenderSession's user edits between begin_edit() and end_edit(), when no wave holds the scope.
class Scene {
 public:
  Scene();
  ~Scene();
  Scene(const Scene&) = delete;
  Scene& operator=(const Scene&) = delete;

  class RenderScope {
   public:
    RenderScope(Scene& scene, const char* what);  // throws BusyError when the scene is rendering
    ~RenderScope();
    RenderScope(const RenderScope&) = delete;
    RenderScope& operator=(const RenderScope&) = delete;

   private:
    Scene& scene_;
  };
  bool rendering() const;

  uint32_t add_mesh(std::string name, const MeshArrays& arrays);  // throws InputError
  uint32_t add_instance(const InstanceDesc& desc);                 // throws InputError
  uint32_t add_material(Material material);
  // Tables that spectral elements refer to by index (Tint::spectrum, FilmElement::film,
  // GlassElement::dispersion).
  int add_spectrum(const DenseSpectrum& spectrum);
  int add_film(ThinFilm film);
  int add_dispersion(RefractiveIndex index);
  uint32_t add_light(const LightDesc& desc);  // returns the light's index
  void set_world(const WorldDesc& desc);
  void set_camera(const CameraDesc& desc);

  // Edits (see above). Ids stay valid; removed ids are reused by the next add.
  void replace_mesh(uint32_t mesh, std::string name, const MeshArrays& arrays);  // throws InputError
  void remove_mesh(uint32_t mesh);  // throws InputError while an instance uses it
  void update_instance(uint32_t instance, const InstanceDesc& desc);  // throws InputError
  // A move: the new matrix, motion keys (empty: static over the shutter) and Vector-pass keys
  // (InstanceDesc::motion_pass; empty: none).
  void set_instance_transform(uint32_t instance, const Transform& world_from_object,
                              const std::vector<Transform>& motion = {}, const std::vector<Transform>& motion_pass = {});
  void remove_instance(uint32_t instance);
  // The material's spectra and films must have been added (add_spectrum, add_film) just before,
  // as for add_material; table entries no material uses any more are dropped.
  void replace_material(uint32_t material, Material replacement);
  void replace_light(uint32_t light, const LightDesc& desc);
  void remove_light(uint32_t light);  // later lights move down by one index
  size_t num_meshes() const;     // live meshes
  size_t num_instances() const;  // live instances
  size_t num_lights() const { return lights_.size(); }
  size_t spectra_table_size() const { return spectra_.size(); }
  size_t films_table_size() const { return films_.size(); }
  // Images of shader programs (one OpenImageIO TextureSystem per scene, made on first use: the
  // first loads the OpenImageIO plugin, base/oiio_plugin.h; throws InputError without it).
  Images& images();
  const Images* image_table() const { return images_.get(); }
  // Scene-wide ids of mesh attribute names that shader programs read.
  int32_t attribute_id(const std::string& name);

  // Builds the BVH and resolves materials as authored; called by the renderer when needed.
  void prepare();
  bool prepared() const { return embree_ != nullptr; }
  // prepare() when not prepared, else commits the edits made since (the top-level BVH).
  void ensure_prepared();
  // Rewrites the materials for a render mode (render_mode.h); instances then see the rewritten
  // ones. Cheap: materials are small and the BVH is kept.
  void prepare_shading(const RenderSettings& settings);
  double bvh_build_seconds() const { return bvh_build_seconds_; }

  // Problems that did not stop the render (degenerate triangles, missing camera, ...).
  std::vector<std::string> warnings() const;
  // Checks what borrowed arrays may have changed since add_mesh (indices); throws InputError.
  void check_meshes() const;

  const EmbreeScene& embree() const { return *embree_; }
  const EmbreeScene* embree_if_prepared() const { return embree_.get(); }
  const Camera& camera() const { return *camera_; }
  bool has_camera() const { return camera_desc_.has_value(); }
  const std::optional<CameraDesc>& camera_desc() const { return camera_desc_; }
  const std::vector<PreparedInstance>& instances() const { return prepared_instances_; }
  const std::vector<InstanceDesc>& instance_descs() const { return instance_descs_; }  // same order
  bool instance_live(size_t instance) const { return instance < instance_live_.size() && instance_live_[instance]; }
  const std::vector<Light>& lights() const { return lights_; }
  Rgb world_radiance() const;                     // premultiplied RGB form (a program's mean over directions)
  const ShaderProgram* world_program() const { return world_.program.get(); }
  int32_t world_radiance_slot() const { return world_.radiance_slot; }
  const DenseSpectrum* world_spectrum() const;    // premultiplied SPD form, or null for an RGB world
  // The spectra table of the current shading preparation (authored + upsampled by the mode).
  const std::vector<DenseSpectrum>& spectra() const { return effective_spectra_; }
  const std::vector<ThinFilm>& films() const { return films_; }
  const std::vector<RefractiveIndex>& dispersions() const { return dispersions_; }
  // The materials instances shade with after prepare_shading(), indexed by Material::id.
  std::vector<const Material*> shading_materials() const;
  // World-space bounds of every instance (after prepare() / ensure_prepared(), so edits move
  // them); empty scene: a unit box.
  Vec3 bounds_min() const { return bounds_min_; }
  Vec3 bounds_max() const { return bounds_max_; }
  // True when some material of a visible instance has a spectral element (as authored).
  bool has_spectral_elements() const;
  RenderMode shading_mode() const { return shading_mode_; }
  size_t num_triangles() const;
  // Something moves over the shutter (an instance, a deforming mesh or the camera): camera
  // samples then carry a time. Valid after prepare().
  bool has_motion() const { return has_motion_; }

 private:
  const TriangleMesh& live_mesh(uint32_t mesh, const char* what) const;  // throws InputError
  void check_instance(const InstanceDesc& desc) const;                    // throws InputError
  PreparedInstance prepared_instance(const InstanceDesc& desc) const;
  void refresh_instance(uint32_t instance);  // prepared_instances_ and the BVH after a desc change
  void drop_unused_tables();
  void update_bounds();  // bounds_min_/max_ from the prepared instances
  void update_motion();  // has_motion_ and the camera's time sampling
  void invalidate() { embree_.reset(); }
  Rgb world_program_mean() const;
  // Locks the scene for one edit; throws BusyError while it renders.
  std::unique_lock<std::mutex> edit(const char* what);
  // Why an instance cannot be rendered ("" when it can); fills its normal matrix.
  std::string instance_problem(const InstanceDesc& desc, float normal_matrix[3][3]) const;
  // The same check for a placement of `mesh` by `world_from_object` (a motion key too).
  std::string placement_problem(uint32_t mesh, const Transform& world_from_object, float normal_matrix[3][3]) const;
  // The instance's motion keys as the BVH uses them, or an empty motion (with `problem` set)
  // when a key is singular, non-finite or places the mesh beyond the coordinate limit: the
  // instance is then rendered without motion blur.
  MotionTransform usable_motion(const InstanceDesc& desc, std::string* problem) const;

  mutable std::mutex mutex_;
  bool rendering_ = false;

  std::vector<std::unique_ptr<TriangleMesh>> meshes_;  // null: removed
  std::vector<uint32_t> free_meshes_;
  std::vector<InstanceDesc> instance_descs_;
  std::vector<char> instance_live_;
  std::vector<uint32_t> free_instances_;
  bool top_level_dirty_ = false;  // instance edits not yet committed to the BVH
  std::vector<std::unique_ptr<Material>> materials_;
  std::vector<Material> effective_materials_;  // materials_ rewritten for shading_mode_
  Material default_material_, effective_default_;
  std::vector<DenseSpectrum> spectra_, effective_spectra_;
  std::vector<ThinFilm> films_;
  std::vector<RefractiveIndex> dispersions_;
  RenderMode shading_mode_ = RenderMode::Hybrid;
  std::optional<DenseSpectrum> world_spectrum_;
  std::vector<Light> lights_;
  WorldDesc world_;
  std::optional<CameraDesc> camera_desc_;
  std::unique_ptr<Images> images_;
  std::vector<std::string> attribute_names_;
  std::optional<Rgb> world_mean_;  // of a world program, once prepared

  std::unique_ptr<EmbreeScene> embree_;
  std::unique_ptr<Camera> camera_;
  std::vector<PreparedInstance> prepared_instances_;
  double bvh_build_seconds_ = 0.0;
  bool has_motion_ = false;
  Vec3 bounds_min_{-1.0f, -1.0f, -1.0f}, bounds_max_{1.0f, 1.0f, 1.0f};
};

}  // namespace morpho
