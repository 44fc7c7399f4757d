#include "shading/noise.h"

#include <algorithm>
#include <bit>
#include <cmath>

namespace morpho::noise {
namespace {

constexpr uint32_t rot(uint32_t x, int k) { return (x << k) | (x >> (32 - k)); }

// lookup3's mix() and final() (http://burtleburtle.net/bob/c/lookup3.c).
constexpr void mix(uint32_t& a, uint32_t& b, uint32_t& c) {
  a -= c; a ^= rot(c, 4);  c += b;
  b -= a; b ^= rot(a, 6);  a += c;
  c -= b; c ^= rot(b, 8);  b += a;
  a -= c; a ^= rot(c, 16); c += b;
  b -= a; b ^= rot(a, 19); a += c;
  c -= b; c ^= rot(b, 4);  b += a;
}

constexpr void final_mix(uint32_t& a, uint32_t& b, uint32_t& c) {
  c ^= b; c -= rot(b, 14);
  a ^= c; a -= rot(c, 11);
  b ^= a; b -= rot(a, 25);
  c ^= b; c -= rot(b, 16);
  a ^= c; a -= rot(c, 4);
  b ^= a; b -= rot(a, 14);
  c ^= b; c -= rot(b, 24);
}

inline uint32_t lookup3_1(uint32_t kx) {
  uint32_t a, b, c;
  a = b = c = 0xdeadbeefu + (1u << 2) + 13u;
  a += kx;
  final_mix(a, b, c);
  return c;
}

inline uint32_t lookup3_2(uint32_t kx, uint32_t ky) {
  uint32_t a, b, c;
  a = b = c = 0xdeadbeefu + (2u << 2) + 13u;
  b += ky;
  a += kx;
  final_mix(a, b, c);
  return c;
}

inline uint32_t lookup3_3(uint32_t kx, uint32_t ky, uint32_t kz) {
  uint32_t a, b, c;
  a = b = c = 0xdeadbeefu + (3u << 2) + 13u;
  c += kz;
  b += ky;
  a += kx;
  final_mix(a, b, c);
  return c;
}

inline uint32_t lookup3_4(uint32_t kx, uint32_t ky, uint32_t kz, uint32_t kw) {
  uint32_t a, b, c;
  a = b = c = 0xdeadbeefu + (4u << 2) + 13u;
  a += kx;
  b += ky;
  c += kz;
  mix(a, b, c);
  a += kw;
  final_mix(a, b, c);
  return c;
}

float uint_to_float_incl(uint32_t n) { return float(n) * (1.0f / float(0xFFFFFFFFu)); }

float fade(float t) { return t * t * t * (t * (t * 6.0f - 15.0f) + 10.0f); }
float negate_if(float v, int condition) { return condition ? -v : v; }
float lerp1(float a, float b, float t) { return a + t * (b - a); }  // Cycles' mix(a, b, t)

float grad1(int hash, float x) {
  const int h = hash & 15;
  const float g = float(1 + (h & 7));
  return negate_if(g, h & 8) * x;
}
float grad2(int hash, float x, float y) {
  const int h = hash & 7;
  const float u = h < 4 ? x : y;
  const float v = 2.0f * (h < 4 ? y : x);
  return negate_if(u, h & 1) + negate_if(v, h & 2);
}
float grad3(int hash, float x, float y, float z) {
  const int h = hash & 15;
  const float u = h < 8 ? x : y;
  const float vt = (h == 12 || h == 14) ? x : z;
  const float v = h < 4 ? y : vt;
  return negate_if(u, h & 1) + negate_if(v, h & 2);
}
float grad4(int hash, float x, float y, float z, float w) {
  const int h = hash & 31;
  const float u = h < 24 ? x : y;
  const float v = h < 16 ? y : z;
  const float s = h < 8 ? z : w;
  return negate_if(u, h & 1) + negate_if(v, h & 2) + negate_if(s, h & 4);
}

float floorfrac(float x, int& i) {
  const float f = std::floor(x);
  i = int(f);
  return x - f;
}

float bi_mix(float v0, float v1, float v2, float v3, float x, float y) {
  const float x1 = 1.0f - x;
  return (1.0f - y) * (v0 * x1 + v1 * x) + y * (v2 * x1 + v3 * x);
}
float tri_mix(const float v[8], float x, float y, float z) {
  const float x1 = 1.0f - x, y1 = 1.0f - y, z1 = 1.0f - z;
  return z1 * (y1 * (v[0] * x1 + v[1] * x) + y * (v[2] * x1 + v[3] * x)) +
         z * (y1 * (v[4] * x1 + v[5] * x) + y * (v[6] * x1 + v[7] * x));
}

int h1(int x) { return int(lookup3_1(uint32_t(x))); }
int h2(int x, int y) { return int(lookup3_2(uint32_t(x), uint32_t(y))); }
int h3(int x, int y, int z) { return int(lookup3_3(uint32_t(x), uint32_t(y), uint32_t(z))); }
int h4(int x, int y, int z, int w) { return int(lookup3_4(uint32_t(x), uint32_t(y), uint32_t(z), uint32_t(w))); }

float perlin_1d(float x) {
  int X;
  const float fx = floorfrac(x, X);
  return lerp1(grad1(h1(X), fx), grad1(h1(X + 1), fx - 1.0f), fade(fx));
}

float perlin_2d(float x, float y) {
  int X, Y;
  const float fx = floorfrac(x, X), fy = floorfrac(y, Y);
  return bi_mix(grad2(h2(X, Y), fx, fy), grad2(h2(X + 1, Y), fx - 1.0f, fy), grad2(h2(X, Y + 1), fx, fy - 1.0f),
                grad2(h2(X + 1, Y + 1), fx - 1.0f, fy - 1.0f), fade(fx), fade(fy));
}

float perlin_3d(float x, float y, float z) {
  int X, Y, Z;
  const float fx = floorfrac(x, X), fy = floorfrac(y, Y), fz = floorfrac(z, Z);
  float v[8];
  for (int c = 0; c < 8; ++c) {  // corner c: bit 0 x, bit 1 y, bit 2 z (tri_mix's v0 .. v7)
    const int dx = c & 1, dy = (c >> 1) & 1, dz = (c >> 2) & 1;
    v[c] = grad3(h3(X + dx, Y + dy, Z + dz), fx - float(dx), fy - float(dy), fz - float(dz));
  }
  return tri_mix(v, fade(fx), fade(fy), fade(fz));
}

float perlin_4d(float x, float y, float z, float w) {
  int X, Y, Z, W;
  const float fx = floorfrac(x, X), fy = floorfrac(y, Y), fz = floorfrac(z, Z), fw = floorfrac(w, W);
  float v[16];
  for (int c = 0; c < 16; ++c) {
    const int dx = c & 1, dy = (c >> 1) & 1, dz = (c >> 2) & 1, dw = (c >> 3) & 1;
    v[c] = grad4(h4(X + dx, Y + dy, Z + dz, W + dw), fx - float(dx), fy - float(dy), fz - float(dz), fw - float(dw));
  }
  const float u = fade(fx), vv = fade(fy), t = fade(fz);
  return lerp1(tri_mix(v, u, vv, t), tri_mix(v + 8, u, vv, t), fade(fw));
}

// Cycles' random_floatN_offset: a per-seed shift of the lattice in [100, 200].
float random_offset(int dimensions, float seed, int component) {
  if (dimensions == 1) return 100.0f + hash_float_to_float(seed) * 100.0f;
  return 100.0f + hash_float2_to_float(seed, float(component)) * 100.0f;
}

void shifted(int dimensions, const float* p, float seed, float* out) {
  for (int i = 0; i < dimensions; ++i) out[i] = p[i] + random_offset(dimensions, seed, i);
}

}  // namespace

uint32_t hash_uint(uint32_t kx) { return lookup3_1(kx); }
uint32_t hash_uint2(uint32_t kx, uint32_t ky) { return lookup3_2(kx, ky); }
uint32_t hash_uint3(uint32_t kx, uint32_t ky, uint32_t kz) { return lookup3_3(kx, ky, kz); }
uint32_t hash_uint4(uint32_t kx, uint32_t ky, uint32_t kz, uint32_t kw) { return lookup3_4(kx, ky, kz, kw); }

float hash_float_to_float(float k) { return uint_to_float_incl(lookup3_1(std::bit_cast<uint32_t>(k))); }
float hash_float2_to_float(float x, float y) {
  return uint_to_float_incl(lookup3_2(std::bit_cast<uint32_t>(x), std::bit_cast<uint32_t>(y)));
}
float hash_float3_to_float(float x, float y, float z) {
  return uint_to_float_incl(lookup3_3(std::bit_cast<uint32_t>(x), std::bit_cast<uint32_t>(y), std::bit_cast<uint32_t>(z)));
}
float hash_float4_to_float(float x, float y, float z, float w) {
  return uint_to_float_incl(lookup3_4(std::bit_cast<uint32_t>(x), std::bit_cast<uint32_t>(y), std::bit_cast<uint32_t>(z),
                                      std::bit_cast<uint32_t>(w)));
}

float snoise(int dimensions, const float* p) {
  float r;
  switch (dimensions) {
    case 1: r = 0.2500f * perlin_1d(p[0]); break;
    case 2: r = 0.6616f * perlin_2d(p[0], p[1]); break;
    case 3: r = 0.9820f * perlin_3d(p[0], p[1], p[2]); break;
    default: r = 0.8344f * perlin_4d(p[0], p[1], p[2], p[3]); break;
  }
  // Cycles applies ensure_finite before the scale; the same for every finite input.
  return std::isfinite(r) ? r : 0.0f;
}

float unoise(int dimensions, const float* p) { return 0.5f * snoise(dimensions, p) + 0.5f; }

float fractal_noise(int dimensions, const float* p, float octaves, float roughness) {
  float fscale = 1.0f, amp = 1.0f, maxamp = 0.0f, sum = 0.0f;
  octaves = std::clamp(octaves, 0.0f, 15.0f);
  const int n = int(octaves);
  const float rough = std::clamp(roughness, 0.0f, 1.0f);
  float q[4];
  auto at_scale = [&]() {
    for (int i = 0; i < dimensions; ++i) q[i] = fscale * p[i];
    return unoise(dimensions, q);
  };
  for (int i = 0; i <= n; ++i) {
    sum += at_scale() * amp;
    maxamp += amp;
    amp *= rough;
    fscale *= 2.0f;
  }
  const float rmd = octaves - std::floor(octaves);
  if (rmd == 0.0f) return sum / maxamp;
  const float sum2 = sum + at_scale() * amp;
  return (1.0f - rmd) * (sum / maxamp) + rmd * (sum2 / (maxamp + amp));
}

float noise_texture(int dimensions, const float* co, float detail, float roughness, float distortion, Vec3* color) {
  dimensions = std::clamp(dimensions, 1, 4);
  float p[4] = {co[0], co[1], co[2], co[3]};
  if (distortion != 0.0f) {
    float d[4], q[4];
    for (int c = 0; c < dimensions; ++c) {
      shifted(dimensions, p, float(c), q);
      d[c] = snoise(dimensions, q) * distortion;
    }
    for (int c = 0; c < dimensions; ++c) p[c] += d[c];
  }
  const float value = fractal_noise(dimensions, p, detail, roughness);
  if (color != nullptr) {
    float q[4];
    shifted(dimensions, p, float(dimensions), q);
    const float g = fractal_noise(dimensions, q, detail, roughness);
    shifted(dimensions, p, float(dimensions + 1), q);
    const float b = fractal_noise(dimensions, q, detail, roughness);
    *color = Vec3(value, g, b);
  }
  return value;
}

}  // namespace morpho::noise
