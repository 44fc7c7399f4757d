// Eight rays in structure-of-arrays form, the layout Embree's rtcIntersect8 reads (RTCRay8): the
// camera's packet is made in it (render/camera_packet.cpp writes each SSE lane's component
// straight into its row) and EmbreeScene::intersect8 copies the rows into Embree's packet, instead
// of storing eight Rays and transposing them back (~40 instructions per camera ray, a sixth of a
// sky sample's cost on Fig. 2a: docs/PERFORMANCE.md, session 14). ray(k) is lane k as a Ray.
#pragma once

#include "geometry/embree_scene.h"

namespace morpho {

struct RayPacket8 {
  alignas(32) float org_x[8] = {};
  alignas(32) float org_y[8] = {};
  alignas(32) float org_z[8] = {};
  alignas(32) float dir_x[8] = {};
  alignas(32) float dir_y[8] = {};
  alignas(32) float dir_z[8] = {};
  alignas(32) float t_min[8] = {};
  alignas(32) float t_max[8] = {};
  alignas(32) float time[8] = {};

  Ray ray(int k) const {
    Ray r;
    r.origin = Vec3(org_x[k], org_y[k], org_z[k]);
    r.direction = Vec3(dir_x[k], dir_y[k], dir_z[k]);
    r.t_min = t_min[k];
    r.t_max = t_max[k];
    r.time = time[k];
    return r;
  }
  void set(int k, const Ray& r) {
    org_x[k] = r.origin.x;
    org_y[k] = r.origin.y;
    org_z[k] = r.origin.z;
    dir_x[k] = r.direction.x;
    dir_y[k] = r.direction.y;
    dir_z[k] = r.direction.z;
    t_min[k] = r.t_min;
    t_max[k] = r.t_max;
    time[k] = r.time;
  }
};

}  // namespace morpho
