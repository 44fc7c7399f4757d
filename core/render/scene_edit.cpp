// Scene edits: adding, replacing and removing meshes, instances, materials, lights, the world
// and the camera, before a render or between a render session's begin_edit() and end_edit().
// An edit made after the first render updates the Embree scene in place (EmbreeScene::set_mesh,
// set_instance) and marks the top level dirty; ensure_prepared() commits it before the next
// render, so an edited scene renders as a freshly built one. Tests: scene_edit_test.cpp.
#include "render/scene.h"

#include <algorithm>
#include <cmath>
#include <type_traits>
#include <variant>

#include "base/error.h"
#include "base/limits.h"
#include "color/colorimetry.h"

namespace morpho {
namespace {

// Calls f(kind, index&) for every table index an element holds: its tint's spectrum, a film's
// stack, a dispersive glass's n(lambda).
enum class Table { Spectrum, Film, Dispersion };
template <class F>
void for_each_table_index(Element& element, F&& f) {
  auto tint = [&](Tint& t) {
    if (t.spectrum >= 0) f(Table::Spectrum, t.spectrum);
  };
  std::visit(
      [&](auto& e) {
        using T = std::decay_t<decltype(e)>;
        if constexpr (std::is_same_v<T, DiffuseElement>) tint(e.albedo);
        else if constexpr (std::is_same_v<T, EmissionElement>) tint(e.radiance);
        else tint(e.tint);
        if constexpr (std::is_same_v<T, FilmElement>) f(Table::Film, e.film);
        if constexpr (std::is_same_v<T, GlassElement>) {
          if (e.dispersion >= 0) f(Table::Dispersion, e.dispersion);
        }
      },
      element);
}

// Keeps the entries of `table` marked in `used`, in order; `used` becomes the old -> new map.
template <class T>
void compact(std::vector<T>& table, std::vector<int>& used) {
  int next = 0;
  for (size_t i = 0; i < table.size(); ++i) {
    if (used[i]) {
      if (int(i) != next) table[size_t(next)] = std::move(table[i]);
      used[i] = next++;
    } else {
      used[i] = -1;
    }
  }
  table.erase(table.begin() + next, table.end());
}

void check_motion_keys(const std::string& name, const std::vector<Transform>& motion) {
  if (motion.size() == 1 || motion.size() > limits::kMaxMotionKeys) {
    throw InputError("instance '" + name + "': motion needs 2 to " + std::to_string(limits::kMaxMotionKeys) +
                     " keys (got " + std::to_string(motion.size()) + ")");
  }
}

// The Vector pass's keys: none, or the previous and the next frame.
void check_motion_pass_keys(const std::string& name, const std::vector<Transform>& motion_pass) {
  if (!motion_pass.empty() && motion_pass.size() != 2) {
    throw InputError("instance '" + name + "': motion_pass needs 2 keys (the previous and the next frame), got " +
                     std::to_string(motion_pass.size()));
  }
}

}  // namespace

uint32_t Scene::add_mesh(std::string name, const MeshArrays& arrays) {
  auto mesh = std::make_unique<TriangleMesh>(std::move(name), arrays);  // validates the indices
  const auto lock = edit("add_mesh");
  uint32_t id;
  if (!free_meshes_.empty()) {
    id = free_meshes_.back();
    free_meshes_.pop_back();
    meshes_[id] = std::move(mesh);
  } else {
    id = uint32_t(meshes_.size());
    meshes_.push_back(std::move(mesh));
  }
  meshes_[id]->bind_attribute_ids(attribute_names_);
  if (embree_) embree_->set_mesh(id, meshes_[id].get());
  return id;
}

void Scene::replace_mesh(uint32_t mesh, std::string name, const MeshArrays& arrays) {
  auto replacement = std::make_unique<TriangleMesh>(std::move(name), arrays);
  const auto lock = edit("replace_mesh");
  live_mesh(mesh, "replace_mesh");
  replacement->bind_attribute_ids(attribute_names_);
  // The new BVH first: the old mesh's arrays stay valid until nothing refers to them.
  if (embree_) embree_->set_mesh(mesh, replacement.get());
  meshes_[mesh] = std::move(replacement);
  if (!embree_) return;
  for (uint32_t i = 0; i < instance_descs_.size(); ++i) {
    if (instance_live_[i] && instance_descs_[i].mesh == mesh) refresh_instance(i);
  }
}

void Scene::remove_mesh(uint32_t mesh) {
  const auto lock = edit("remove_mesh");
  live_mesh(mesh, "remove_mesh");
  for (uint32_t i = 0; i < instance_descs_.size(); ++i) {
    if (instance_live_[i] && instance_descs_[i].mesh == mesh) {
      throw InputError("remove_mesh: mesh '" + meshes_[mesh]->name() + "' is still used by instance " + std::to_string(i));
    }
  }
  if (embree_) embree_->set_mesh(mesh, nullptr);
  meshes_[mesh].reset();
  free_meshes_.push_back(mesh);
  top_level_dirty_ = true;
}

void Scene::check_instance(const InstanceDesc& desc) const {
  live_mesh(desc.mesh, "instance");
  check_motion_keys(desc.name, desc.motion);
  check_motion_pass_keys(desc.name, desc.motion_pass);
  for (int32_t id : desc.materials) {
    if (id >= int32_t(materials_.size())) {
      throw InputError("instance: material id " + std::to_string(id) + " does not exist (" +
                       std::to_string(materials_.size()) + " materials)");
    }
  }
}

uint32_t Scene::add_instance(const InstanceDesc& desc) {
  const auto lock = edit("add_instance");
  check_instance(desc);
  uint32_t id;
  if (!free_instances_.empty()) {
    id = free_instances_.back();
    free_instances_.pop_back();
    instance_descs_[id] = desc;
    instance_live_[id] = 1;
  } else {
    id = uint32_t(instance_descs_.size());
    instance_descs_.push_back(desc);
    instance_live_.push_back(1);
  }
  if (embree_) refresh_instance(id);
  return id;
}

void Scene::update_instance(uint32_t instance, const InstanceDesc& desc) {
  const auto lock = edit("update_instance");
  if (instance >= instance_descs_.size() || !instance_live_[instance]) {
    throw InputError("update_instance: instance id " + std::to_string(instance) + " does not exist");
  }
  check_instance(desc);
  instance_descs_[instance] = desc;
  if (embree_) refresh_instance(instance);
}

void Scene::set_instance_transform(uint32_t instance, const Transform& world_from_object,
                                   const std::vector<Transform>& motion, const std::vector<Transform>& motion_pass) {
  const auto lock = edit("set_instance_transform");
  if (instance >= instance_descs_.size() || !instance_live_[instance]) {
    throw InputError("set_instance_transform: instance id " + std::to_string(instance) + " does not exist");
  }
  check_motion_keys(instance_descs_[instance].name, motion);
  check_motion_pass_keys(instance_descs_[instance].name, motion_pass);
  instance_descs_[instance].world_from_object = world_from_object;
  instance_descs_[instance].motion = motion;
  instance_descs_[instance].motion_pass = motion_pass;
  if (embree_) refresh_instance(instance);
}

void Scene::remove_instance(uint32_t instance) {
  const auto lock = edit("remove_instance");
  if (instance >= instance_descs_.size() || !instance_live_[instance]) {
    throw InputError("remove_instance: instance id " + std::to_string(instance) + " does not exist");
  }
  instance_live_[instance] = 0;
  instance_descs_[instance] = InstanceDesc{};
  free_instances_.push_back(instance);
  if (embree_) {
    prepared_instances_[instance] = PreparedInstance{};
    prepared_instances_[instance].slot_materials.push_back(&default_material_);
    embree_->remove_instance(instance);
    top_level_dirty_ = true;
  }
}

void Scene::refresh_instance(uint32_t instance) {
  if (prepared_instances_.size() <= instance) prepared_instances_.resize(instance + 1);
  const InstanceDesc& desc = instance_descs_[instance];
  prepared_instances_[instance] = prepared_instance(desc);
  const PreparedInstance& inst = prepared_instances_[instance];
  embree_->set_instance(instance, inst.mesh ? desc.mesh : Hit::kInvalid, desc.world_from_object,
                        inst.motion.empty() ? nullptr : &inst.motion);
  top_level_dirty_ = true;
}

uint32_t Scene::add_material(Material material) {
  const auto lock = edit("add_material");
  material.finalize();
  materials_.push_back(std::make_unique<Material>(std::move(material)));
  return uint32_t(materials_.size() - 1);
}

void Scene::replace_material(uint32_t material, Material replacement) {
  const auto lock = edit("replace_material");
  if (material >= materials_.size()) {
    throw InputError("replace_material: material id " + std::to_string(material) + " does not exist");
  }
  replacement.finalize();
  *materials_[material] = std::move(replacement);  // in place: prepared instances keep their pointers
  drop_unused_tables();
}

// A replaced material leaves its spectra and films behind; without this, every colour edit in
// the viewport would grow the tables the spectral setup prepares at each restart.
void Scene::drop_unused_tables() {
  std::vector<int> spectra(spectra_.size(), 0), films(films_.size(), 0), dispersions(dispersions_.size(), 0);
  auto mark = [&](Table table, int& index) {
    (table == Table::Spectrum ? spectra : table == Table::Film ? films : dispersions)[size_t(index)] = 1;
  };
  for (auto& m : materials_)
    for (Element& e : m->elements) for_each_table_index(e, mark);
  for (Element& e : default_material_.elements) for_each_table_index(e, mark);
  compact(spectra_, spectra);
  compact(films_, films);
  compact(dispersions_, dispersions);
  auto remap = [&](Table table, int& index) {
    index = (table == Table::Spectrum ? spectra : table == Table::Film ? films : dispersions)[size_t(index)];
  };
  for (auto& m : materials_) {
    for (Element& e : m->elements) for_each_table_index(e, remap);
    m->finalize();  // its derived emission tint refers to the table too
  }
  for (Element& e : default_material_.elements) for_each_table_index(e, remap);
}

// Materials, lights and the world are read at render time (prepare_shading, the spectral
// tables, the integrator): adding or changing them leaves the BVH as it is.
int Scene::add_spectrum(const DenseSpectrum& spectrum) {
  const auto lock = edit("add_spectrum");
  for (int i = 0; i < DenseSpectrum::size(); ++i) {
    if (!std::isfinite(spectrum[i]) || spectrum[i] < 0.0f) throw InputError("spectra must be finite and non-negative");
  }
  spectra_.push_back(spectrum);
  return int(spectra_.size() - 1);
}

int Scene::add_film(ThinFilm film) {
  const auto lock = edit("add_film");
  films_.push_back(std::move(film));
  return int(films_.size() - 1);
}

int Scene::add_dispersion(RefractiveIndex index) {
  const auto lock = edit("add_dispersion");
  dispersions_.push_back(std::move(index));
  return int(dispersions_.size() - 1);
}

uint32_t Scene::add_light(const LightDesc& desc) {
  Light light(desc);  // validates before taking the lock
  const auto lock = edit("add_light");
  lights_.push_back(std::move(light));
  return uint32_t(lights_.size() - 1);
}

void Scene::replace_light(uint32_t light, const LightDesc& desc) {
  Light replacement(desc);
  const auto lock = edit("replace_light");
  if (light >= lights_.size()) throw InputError("replace_light: light " + std::to_string(light) + " does not exist");
  lights_[light] = std::move(replacement);
}

void Scene::remove_light(uint32_t light) {
  const auto lock = edit("remove_light");
  if (light >= lights_.size()) throw InputError("remove_light: light " + std::to_string(light) + " does not exist");
  lights_.erase(lights_.begin() + light);
}

void Scene::set_world(const WorldDesc& desc) {
  const auto lock = edit("set_world");
  if (!desc.color.is_finite() || !std::isfinite(desc.strength)) throw InputError("world: 'color' and 'strength' must be finite");
  if (!(desc.color.max_component() * double(desc.strength) <= limits::kMaxEmission) || desc.strength < 0.0f ||
      desc.color.r < 0.0f || desc.color.g < 0.0f || desc.color.b < 0.0f) {
    throw InputError("world: 'color' x 'strength' must be non-negative and at most 1e20");
  }
  world_ = desc;
  world_spectrum_.reset();
  world_mean_.reset();
  if (desc.spectrum) {
    const float luminance = xyz_from_emission(*desc.spectrum).y;
    if (!(luminance > 0.0f) || !std::isfinite(luminance) || desc.spectrum->min_value() < 0.0f) {
      throw InputError("world: its 'spectrum' must be non-negative with a visible (non-zero) luminance");
    }
    world_spectrum_ = *desc.spectrum * (desc.strength / luminance);
  }
}

void Scene::set_camera(const CameraDesc& desc) {
  auto camera = std::make_unique<Camera>(desc);  // throws on invalid parameters now, not at render time
  const auto lock = edit("set_camera");
  camera_desc_ = desc;
  if (embree_) {  // the BVH does not depend on the camera
    camera_ = std::move(camera);
    update_motion();  // the camera's own motion keys may have come or gone
  }
  if (world_.program) world_mean_.reset();  // recomputed from the new position (ensure_prepared)
}

}  // namespace morpho
