// What a shader program may read at one shading point, with the meaning Cycles gives its
// ShaderData (intern/cycles/kernel/types.h): position, normals facing the incoming ray, the
// incoming direction, the triangle and barycentrics for mesh attributes, the object's
// transforms, the camera, and a compact ray differential (Cycles' sd->dP: the width of a
// pixel's footprint at the point) for bump and texture filtering.
#pragma once

#include <cstdint>

#include "base/math.h"

namespace morpho {

class Camera;
class TriangleMesh;
struct PreparedInstance;

struct ShaderGlobals {
  Vec3 p;              // world position; the unit ray direction for the world (background)
  Vec3 ng;             // geometric normal on the incoming side (sd->Ng)
  Vec3 n;              // interpolated shading normal on the incoming side (sd->N)
  Vec3 incoming;       // unit vector towards the viewer (sd->I)
  bool backfacing = false;
  bool background = false;   // the world's program: no object, no attributes
  bool camera_ray = false;   // seen directly by the camera (Window coordinates of ortho cameras)
  Vec3 ray_origin;
  float footprint = 0.0f;    // compact differential (world units; radians for the background)

  // Mesh hit (null for the background).
  const PreparedInstance* instance = nullptr;
  const TriangleMesh* mesh = nullptr;
  uint32_t triangle = 0;
  float u = 0.0f, v = 0.0f;  // Embree barycentrics: p = (1 - u - v) p0 + u p1 + v p2
  Vec3 du_dp, dv_dp;         // gradients of u and v in the triangle's plane (world space)

  const Camera* camera = nullptr;

  // Displacements for finite differences: none, dP.dx, dP.dy (Cycles' differential_from_compact:
  // footprint times an orthonormal pair around Ng).
  Vec3 offsets[3];
  void set_offsets();
};

// Cycles' make_orthonormals (util/math.h): the tangent pair its compact differentials use.
void make_orthonormals(Vec3 n, Vec3& a, Vec3& b);

}  // namespace morpho
