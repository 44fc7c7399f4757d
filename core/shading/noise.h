// Blender's procedural noise, bit for bit the algorithm of Cycles 3.4 (intern/cycles/util/hash.h,
// kernel/svm/noise.h, fractal_noise.h, noisetex.h): Bob Jenkins' lookup3 hash of the integer
// lattice, Perlin's improved gradient noise in 1-4 dimensions with OSL's range scales, fractal
// sums over octaves, and the Noise Texture's distortion and colour channels.
#pragma once

#include <cstdint>

#include "base/math.h"

namespace morpho::noise {

uint32_t hash_uint(uint32_t kx);
uint32_t hash_uint2(uint32_t kx, uint32_t ky);
uint32_t hash_uint3(uint32_t kx, uint32_t ky, uint32_t kz);
uint32_t hash_uint4(uint32_t kx, uint32_t ky, uint32_t kz, uint32_t kw);

// Hashes of float bit patterns to [0, 1].
float hash_float_to_float(float k);
float hash_float2_to_float(float x, float y);
float hash_float3_to_float(float x, float y, float z);
float hash_float4_to_float(float x, float y, float z, float w);

// Signed noise in about [-1, 1] (OSL's scales), unsigned in [0, 1]: 0.5 * snoise + 0.5.
float snoise(int dimensions, const float* p);
float unoise(int dimensions, const float* p);

// Cycles' fractal_noise_Nd: `octaves` (Detail) in [0, 15], fractional octaves blended.
float fractal_noise(int dimensions, const float* p, float octaves, float roughness);

// The Noise Texture node at an already scaled position p (dimensions 1-4: w; x, y; x, y, z;
// x, y, z, w). `color` may be null when the Color output is not used.
float noise_texture(int dimensions, const float* p, float detail, float roughness, float distortion, Vec3* color);

}  // namespace morpho::noise
