#include "render/surface_point.h"

#include <algorithm>
#include <cmath>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "base/limits.h"
#include "render/scene.h"

namespace morpho {
namespace {

Vec3 normal_to_world(const float m[3][3], Vec3 n) {
  return {m[0][0] * n.x + m[0][1] * n.y + m[0][2] * n.z, m[1][0] * n.x + m[1][1] * n.y + m[1][2] * n.z,
          m[2][0] * n.x + m[2][1] * n.y + m[2][2] * n.z};
}

// What does not depend on how the corners were found: the ray offset, the material and the
// hit's ids (sp.p and sp.ng set).
void finish_surface_point(const PreparedInstance& inst, const Hit& hit, SurfacePoint& sp) {
  const float scale = std::max({std::abs(sp.p.x), std::abs(sp.p.y), std::abs(sp.p.z), 1.0f});
  sp.offset = 2e-5f * scale;
  sp.material = inst.material(inst.mesh->material_slot(hit.triangle));
  sp.instance = hit.instance;
  sp.triangle = hit.triangle;
  sp.u = hit.u;
  sp.v = hit.v;
  sp.p_shadow = sp.p;
}

// Hanika 2021, "Hacking the Shadow Terminator" (Ray Tracing Gems II, ch. 4): project p onto the
// tangent plane of each vertex normal it lies below and interpolate, so shadow rays of coarse
// smooth-shaded meshes leave from the curved surface the normals describe, not the flat facet.
void shift_shadow_point(const PreparedInstance& inst, const Hit& hit, const float normal_matrix[3][3], const Vec3 corners[3],
                        float w, SurfacePoint& sp) {
  const float bary[3] = {w, hit.u, hit.v};
  Vec3 shift;
  for (int c = 0; c < 3; ++c) {
    Vec3 n = normalize(normal_to_world(normal_matrix, inst.mesh->corner_normal(hit.triangle, c)));
    if (!is_finite(n)) continue;
    if (dot(n, sp.ng) < 0.0f) n = -n;
    shift -= n * (std::min(0.0f, dot(sp.p - corners[c], n)) * bary[c]);
  }
  if (is_finite(shift)) sp.p_shadow = sp.p + shift * inst.terminator_offset;
}

#if defined(__SSE2__)
// The hit set-up of a static instance in SSE registers (x, y, z, 0). Every lane computes what
// the scalar code computes for that component, operation for operation and in the same order
// (packed IEEE adds, multiplies, divisions and square roots round as the scalar ones do; this
// file is built with -ffp-contract=off, core/render/CMakeLists.txt, so that no -march contracts
// either side into FMA), so the floats are those of
// surface_point_from_triangle bit for bit (SurfacePointFromHit.* checks it). The scalar code
// moved each Vec3 through memory and a 84-byte TriangleAtTime: ~530 instructions per hit, the
// largest single part of a diffuse room's shading (docs/PERFORMANCE.md, session 10).
namespace sse {

inline __m128 load3(const float* p) {
  const __m128 xy = _mm_castpd_ps(_mm_load_sd(reinterpret_cast<const double*>(p)));
  return _mm_movelh_ps(xy, _mm_load_ss(p + 2));
}
inline void store3(Vec3& out, __m128 v) {
  _mm_storel_pi(reinterpret_cast<__m64*>(&out.x), v);
  _mm_store_ss(&out.z, _mm_movehl_ps(v, v));
}
inline Vec3 vec3(__m128 v) {
  Vec3 out;
  store3(out, v);
  return out;
}
template <int i>
inline __m128 lane(__m128 v) {
  return _mm_shuffle_ps(v, v, _MM_SHUFFLE(i, i, i, i));
}
inline __m128 negate(__m128 v) { return _mm_xor_ps(v, _mm_set1_ps(-0.0f)); }
// a.x * b.x + a.y * b.y + a.z * b.z, left to right.
inline float dot3(__m128 a, __m128 b) {
  const __m128 m = _mm_mul_ps(a, b);
  return _mm_cvtss_f32(_mm_add_ss(_mm_add_ss(m, lane<1>(m)), _mm_movehl_ps(m, m)));
}
// (a.y b.z - a.z b.y, a.z b.x - a.x b.z, a.x b.y - a.y b.x).
inline __m128 cross3(__m128 a, __m128 b) {
  const __m128 a_yzx = _mm_shuffle_ps(a, a, _MM_SHUFFLE(3, 0, 2, 1)), b_zxy = _mm_shuffle_ps(b, b, _MM_SHUFFLE(3, 1, 0, 2));
  const __m128 a_zxy = _mm_shuffle_ps(a, a, _MM_SHUFFLE(3, 1, 0, 2)), b_yzx = _mm_shuffle_ps(b, b, _MM_SHUFFLE(3, 0, 2, 1));
  return _mm_sub_ps(_mm_mul_ps(a_yzx, b_zxy), _mm_mul_ps(a_zxy, b_yzx));
}
// normalize(): v / |v|, or +Z where |v| is not positive.
inline __m128 normalize3(__m128 v) {
  const float len = std::sqrt(dot3(v, v));
  return len > 0.0f ? _mm_div_ps(v, _mm_set1_ps(len)) : _mm_setr_ps(0.0f, 0.0f, 1.0f, 0.0f);
}
inline bool finite3(__m128 v) {
  const __m128 zero_if_finite = _mm_sub_ps(v, v);  // NaN for infinities and NaN
  return (_mm_movemask_ps(_mm_cmpeq_ps(zero_if_finite, zero_if_finite)) & 7) == 7;
}
inline __m128 select(bool a, __m128 x, __m128 y) { return a ? x : y; }
// ((c0 x + c1 y) + c2 z) as Transform::vector / the normal matrix's rows compute each component.
inline __m128 linear(const __m128 c[3], __m128 p) {
  return _mm_add_ps(_mm_add_ps(_mm_mul_ps(c[0], lane<0>(p)), _mm_mul_ps(c[1], lane<1>(p))), _mm_mul_ps(c[2], lane<2>(p)));
}
// (a w + b u) + c v: the barycentric interpolations (sp.p, the corner normals).
inline __m128 interpolate(__m128 a, __m128 b, __m128 c, float w, float u, float v) {
  return _mm_add_ps(_mm_add_ps(_mm_mul_ps(a, _mm_set1_ps(w)), _mm_mul_ps(b, _mm_set1_ps(u))), _mm_mul_ps(c, _mm_set1_ps(v)));
}

template <bool kKeepShaderGlobals>
bool static_surface_point(const PreparedInstance& inst, const Ray& ray, const Hit& hit, SurfacePoint& sp) {
  const TriangleMesh& mesh = *inst.mesh;
  const MeshArrays& arrays = mesh.arrays();
  const uint32_t* t = arrays.triangles + 3 * size_t(hit.triangle);
  const __m128 r0 = load3(arrays.vertices + 3 * size_t(t[0]));
  const __m128 r1 = load3(arrays.vertices + 3 * size_t(t[1]));
  const __m128 r2 = load3(arrays.vertices + 3 * size_t(t[2]));
  const __m128 ng_object = cross3(_mm_sub_ps(r1, r0), _mm_sub_ps(r2, r0));  // PreparedInstance::rest_triangle
  // Transform::point: ((m[i][0] x + m[i][1] y) + m[i][2] z) + m[i][3] in lane i.
  const auto& m = inst.world_from_object.m;
  const __m128 columns[3] = {_mm_setr_ps(m[0][0], m[1][0], m[2][0], 0.0f), _mm_setr_ps(m[0][1], m[1][1], m[2][1], 0.0f),
                             _mm_setr_ps(m[0][2], m[1][2], m[2][2], 0.0f)};
  const __m128 translation = _mm_setr_ps(m[0][3], m[1][3], m[2][3], 0.0f);
  const __m128 p0 = _mm_add_ps(linear(columns, r0), translation);
  const __m128 p1 = _mm_add_ps(linear(columns, r1), translation);
  const __m128 p2 = _mm_add_ps(linear(columns, r2), translation);

  const float w = 1.0f - hit.u - hit.v;
  const __m128 p = interpolate(p0, p1, p2, w, hit.u, hit.v);
  store3(sp.p, p);
  const __m128 e1 = _mm_sub_ps(p1, p0), e2 = _mm_sub_ps(p2, p0);
  const __m128 ng_raw = inst.mirrored ? cross3(e2, e1) : cross3(e1, e2);  // PreparedInstance::mirrored
  const float extent = std::max({std::abs(sp.p.x), std::abs(sp.p.y), std::abs(sp.p.z)});
  if (!(dot3(ng_raw, ng_raw) > 0.0f) || !(extent <= limits::kMaxCoordinate)) return false;
  const __m128 ng = normalize3(ng_raw);

  // TriangleMesh::shading_normal, then the normal matrix.
  __m128 n_object = ng_object;
  if (arrays.corner_normals) {
    const float* n = arrays.corner_normals + 9 * size_t(hit.triangle);
    const __m128 interpolated = interpolate(load3(n), load3(n + 3), load3(n + 6), w, hit.u, hit.v);
    const float len2 = dot3(interpolated, interpolated);
    if (len2 > 1e-12f && std::isfinite(len2)) n_object = interpolated;
  }
  const float(&nm)[3][3] = inst.normal_matrix;
  const __m128 normal_columns[3] = {_mm_setr_ps(nm[0][0], nm[1][0], nm[2][0], 0.0f), _mm_setr_ps(nm[0][1], nm[1][1], nm[2][1], 0.0f),
                                    _mm_setr_ps(nm[0][2], nm[1][2], nm[2][2], 0.0f)};
  __m128 ns = normalize3(linear(normal_columns, n_object));
  if (!finite3(ns)) ns = ng;

  const __m128 wo = negate(normalize3(load3(&ray.direction.x)));
  const bool front = dot3(ng, wo) >= 0.0f;
  const __m128 ng_sided = select(front, ng, negate(ng));
  const __m128 n_interpolated = select(front, ns, negate(ns));  // Cycles' sd->N, before the turns below
  if (dot3(ns, ng) < 0.0f) ns = negate(ns);  // corner normals pointing against the face
  __m128 ns_sided = select(front, ns, negate(ns));
  if (dot3(ns_sided, wo) <= 0.0f) ns_sided = ng_sided;  // interpolated normal facing away from the viewer
  store3(sp.wo, wo);
  sp.front = front;
  store3(sp.ng, ng_sided);
  store3(sp.ns, ns_sided);
  finish_surface_point(inst, hit, sp);
  if (kKeepShaderGlobals || sp.material->program) {
    sp.n_interpolated = vec3(n_interpolated);
    sp.edge1 = vec3(e1);
    sp.edge2 = vec3(e2);
  }
  if (inst.terminator_offset > 0.0f && mesh.has_normals()) {
    const Vec3 corners[3] = {vec3(p0), vec3(p1), vec3(p2)};
    shift_shadow_point(inst, hit, inst.normal_matrix, corners, w, sp);
  }
  return true;
}

}  // namespace sse
#endif

template <bool kKeepShaderGlobals>
bool triangle_surface_point(const Scene& scene, const Ray& ray, const Hit& hit, SurfacePoint& sp) {
  const PreparedInstance& inst = scene.instances()[hit.instance];
  // Where the triangle was at the ray's time (motion blur; the static placement otherwise).
  const TriangleAtTime tri = inst.triangle_at(hit.triangle, ray.time);
  const Vec3 p0 = tri.p0, p1 = tri.p1, p2 = tri.p2;
  const Vec3 ng_object = tri.ng_object;
  const float w = 1.0f - hit.u - hit.v;
  sp.p = p0 * w + p1 * hit.u + p2 * hit.v;
  const Vec3 e1 = p1 - p0, e2 = p2 - p0;
  const Vec3 ng_raw = inst.mirrored ? cross(e2, e1) : cross(e1, e2);  // PreparedInstance::mirrored
  // Non-finite or beyond the coordinate limit (a vertex array changed after add_mesh): no
  // ray may start there (Embree rejects origins beyond ~1.8e18).
  const float extent = std::max({std::abs(sp.p.x), std::abs(sp.p.y), std::abs(sp.p.z)});
  if (!(dot(ng_raw, ng_raw) > 0.0f) || !(extent <= limits::kMaxCoordinate)) return false;
  const Vec3 ng = normalize(ng_raw);
  // The shading normal goes through the normal matrix, as the corner normals are object space.
  Vec3 ns = normalize(tri.normal_to_world(inst.mesh->shading_normal(hit.triangle, hit.u, hit.v, ng_object)));
  if (!is_finite(ns)) ns = ng;

  sp.wo = -normalize(ray.direction);
  sp.front = dot(ng, sp.wo) >= 0.0f;
  sp.ng = sp.front ? ng : -ng;
  const Vec3 n_interpolated = sp.front ? ns : -ns;  // Cycles' sd->N, before the turns below
  if (dot(ns, ng) < 0.0f) ns = -ns;  // corner normals pointing against the face
  sp.ns = sp.front ? ns : -ns;
  if (dot(sp.ns, sp.wo) <= 0.0f) sp.ns = sp.ng;  // interpolated normal facing away from the viewer
  finish_surface_point(inst, hit, sp);
  // Only a node program (shader_globals_from_hit) and the Normal pass read them: other hits skip the stores.
  if (kKeepShaderGlobals || sp.material->program) {
    sp.n_interpolated = n_interpolated;
    sp.edge1 = e1;
    sp.edge2 = e2;
  }
  if (inst.terminator_offset > 0.0f && inst.mesh->has_normals()) {
    const Vec3 corners[3] = {p0, p1, p2};
    shift_shadow_point(inst, hit, tri.normal_matrix, corners, w, sp);
  }
  return true;
}

// The shader globals are a template argument so that the hits that never keep them (every
// path vertex but the camera hit with a Normal pass) test nothing more than the program.
template <bool kKeepShaderGlobals>
bool hit_surface_point(const Scene& scene, const Ray& ray, const Hit& hit, SurfacePoint& sp) {
#if defined(__SSE2__)
  const PreparedInstance& inst = scene.instances()[hit.instance];
  if (!inst.moves()) return sse::static_surface_point<kKeepShaderGlobals>(inst, ray, hit, sp);
#endif
  return triangle_surface_point<kKeepShaderGlobals>(scene, ray, hit, sp);
}

}  // namespace

bool surface_point_from_triangle(const Scene& scene, const Ray& ray, const Hit& hit, SurfacePoint& sp) {
  return triangle_surface_point<false>(scene, ray, hit, sp);
}

bool surface_point_from_hit(const Scene& scene, const Ray& ray, const Hit& hit, SurfacePoint& sp) {
  return hit_surface_point<false>(scene, ray, hit, sp);
}

bool surface_point_with_globals_from_hit(const Scene& scene, const Ray& ray, const Hit& hit, SurfacePoint& sp) {
  return hit_surface_point<true>(scene, ray, hit, sp);
}

}  // namespace morpho
