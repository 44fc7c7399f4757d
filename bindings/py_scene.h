// morpho_core.Scene's C++ side: the core Scene plus the numpy arrays it reads in place, and the
// edit guard that pauses the render session drawing this scene while it changes.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <string>
#include <vector>

#include "render/render_session.h"
#include "render/scene.h"

namespace morpho::bindings {

namespace py = pybind11;

class PyScene {
 public:
  uint32_t add_mesh(const std::string& name, const py::object& vertices, const py::object& triangles,
                    const py::object& corner_normals, const py::object& corner_uvs, const py::object& material_indices,
                    const py::object& attributes, const py::object& texture_space, const py::object& motion_vertices);
  void replace_mesh(uint32_t mesh, const std::string& name, const py::object& vertices, const py::object& triangles,
                    const py::object& corner_normals, const py::object& corner_uvs, const py::object& material_indices,
                    const py::object& attributes, const py::object& texture_space, const py::object& motion_vertices);
  void remove_mesh(uint32_t mesh);
  uint32_t add_instance(uint32_t mesh, const py::object& matrix, const std::vector<int32_t>& materials, int32_t object_id,
                        const std::string& name, float terminator_offset, const std::string& asset_name,
                        const py::object& motion, const py::object& motion_pass);
  void update_instance(uint32_t instance, uint32_t mesh, const py::object& matrix, const std::vector<int32_t>& materials,
                       int32_t object_id, const std::string& name, float terminator_offset, const std::string& asset_name,
                       const py::object& motion, const py::object& motion_pass);
  // A move: the new matrix, motion keys (None: static) and Vector-pass keys (None: none); no
  // mesh BVH is rebuilt.
  void set_instance_transform(uint32_t instance, const py::object& matrix, const py::object& motion,
                              const py::object& motion_pass);
  void remove_instance(uint32_t instance);
  uint32_t add_material(const py::object& desc);
  void replace_material(uint32_t material, const py::object& desc);
  uint32_t add_light(const py::object& desc);
  void replace_light(uint32_t light, const py::object& desc);
  void remove_light(uint32_t light);
  void set_world(const py::object& desc);
  void set_camera(const py::object& desc);

  // `arrays`: "numpy" (the images as numpy arrays) or "memoryview" (float32 memoryviews, for a
  // process that does not import numpy: a farm tile).
  py::dict render(const py::object& settings, const py::object& progress, const py::object& cancel,
                  const std::string& arrays);
  py::dict benchmark(int threads, int repeats);
  py::dict benchmark_path(const py::object& settings, int repeats);

  Scene& scene() { return scene_; }
  // The session rendering this scene (null: none). Every edit above pauses it for its duration.
  void attach(RenderSession* session);
  void detach() { session_ = nullptr; }

 private:
  // Pauses the attached session (GIL released while the wave in flight stops) for one edit.
  class Edit {
   public:
    explicit Edit(PyScene& scene, unsigned changes = kSessionSceneChanged);
    ~Edit();
    Edit(const Edit&) = delete;
    Edit& operator=(const Edit&) = delete;

   private:
    RenderSession* session_;
    unsigned changes_;
  };

  MeshArrays mesh_arrays(const py::object& vertices, const py::object& triangles, const py::object& corner_normals,
                         const py::object& corner_uvs, const py::object& material_indices, const py::object& attributes,
                         const py::object& texture_space, const py::object& motion_vertices,
                         std::vector<py::object>& keep);
  // The arguments of add_instance / update_instance, checked as add_instance checks them; `what`
  // names the method in messages.
  InstanceDesc instance_desc(const char* what, uint32_t mesh, const py::object& matrix,
                             const std::vector<int32_t>& materials, int32_t object_id, const std::string& name,
                             float terminator_offset, const std::string& asset_name, const py::object& motion,
                             const py::object& motion_pass);

  Scene scene_;
  std::vector<std::vector<py::object>> mesh_arrays_;  // per mesh id: the arrays it reads in place
  RenderSession* session_ = nullptr;
};

}  // namespace morpho::bindings
