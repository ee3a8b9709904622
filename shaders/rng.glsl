// rng.glsl — counter-based random numbers: a value is a pure hash of (pixel, sample index,
// dimension, seed), so sample s of pixel p is the same however the samples are split into
// frames. Hash: pcg4d (Jarzynski & Olano, "Hash Functions for GPU Rendering", JCGT 2020).
#ifndef DRT_RNG_GLSL
#define DRT_RNG_GLSL

uvec4 pcg4d(uvec4 v) {
    v = v * 1664525u + 1013904223u;
    v.x += v.y * v.w;
    v.y += v.z * v.x;
    v.z += v.x * v.y;
    v.w += v.y * v.z;
    v ^= v >> 16u;
    v.x += v.y * v.w;
    v.y += v.z * v.x;
    v.z += v.x * v.y;
    v.w += v.y * v.z;
    return v;
}

// One 32-bit hash of four keys.
uint hash4(uint a, uint b, uint c, uint d) { return pcg4d(uvec4(a, b, c, d)).x; }

// 24 high bits to a float in [0, 1): exactly representable, never 1.
float uint_to_unit(uint x) { return float(x >> 8u) * (1.0 / 16777216.0); }
vec2 uint_to_unit(uvec2 x) { return vec2(x >> 8u) * (1.0 / 16777216.0); }

#endif
