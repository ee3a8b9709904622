// film.glsl — the accumulation buffer both render kernels add their samples to (layout.h,
// ACCUM_*): per pixel the sum of its samples' radiance, exact, and their count. The box pixel
// filter: the image is sum / count (host/render/renderer.cpp divides). Each sample is rounded
// once, to the nearest 2^-64, into a 128-bit fixed-point number; from there on every addition
// is an exact integer addition, so the sum of a pixel's samples is the same bits whatever
// order and grouping they were added in: one pass or many, split into tiles or sample ranges
// on several machines and merged (integer sums, unlike float and even Kahan-compensated float
// sums, are associative). Its rounding, at most 2^-65 a sample, is far below float's.
#ifndef DRT_FILM_GLSL
#define DRT_FILM_GLSL

#include "bindings.glsl"

// The r, g and b sums of some samples, 128-bit fixed point (layout.h).
struct FilmSum {
    uvec4 r;
    uvec4 g;
    uvec4 b;
};

const FilmSum FILM_ZERO = FilmSum(uvec4(0u), uvec4(0u), uvec4(0u));

// v >= 0 as 128-bit fixed point, rounded to the nearest unit (2^-ACCUM_FRACTION_BITS).
// v = m 2^(e - 150) for a normal float with biased exponent e and 24-bit significand m, so the
// fixed-point value is m shifted left by e - 150 + ACCUM_FRACTION_BITS.
uvec4 to_fixed(float v) {
    uint bits = floatBitsToUint(min(v, ACCUM_MAX_SAMPLE));
    int e = int(bits >> 23u);
    if (e == 0) return uvec4(0u); // zero, or a denormal (below 2^-126: nothing at 2^-64)
    uint m = (bits & 0x7fffffu) | 0x800000u;
    int shift = e - 150 + int(ACCUM_FRACTION_BITS);
    if (shift < 0) { // below one unit per bit of m: round m >> k to nearest
        if (shift < -24) return uvec4(0u); // below half a unit
        uint k = uint(-shift);
        return uvec4((m + (1u << (k - 1u))) >> k, 0u, 0u, 0u);
    }
    uint w = uint(shift) >> 5u; // the word m's low bit lands in: 0, 1 or 2 (v <= 2^40)
    uint b = uint(shift) & 31u;
    uint lo = m << b;
    uint hi = b == 0u ? 0u : m >> (32u - b); // GLSL leaves a shift by 32 undefined
    return uvec4(w == 0u ? lo : 0u, w == 1u ? lo : (w == 0u ? hi : 0u),
                 w == 2u ? lo : (w == 1u ? hi : 0u), w == 3u ? lo : (w == 2u ? hi : 0u));
}

// a + b modulo 2^128, word by word with carries.
uvec4 add_fixed(uvec4 a, uvec4 b) {
    uvec4 r;
    uint carry, c1, c2;
    r.x = uaddCarry(a.x, b.x, carry);
    r.y = uaddCarry(a.y, b.y, c1);
    r.y = uaddCarry(r.y, carry, c2);
    carry = c1 | c2; // both cannot be 1: a.y + b.y overflowing leaves at most 2^32 - 2
    r.z = uaddCarry(a.z, b.z, c1);
    r.z = uaddCarry(r.z, carry, c2);
    carry = c1 | c2;
    r.w = a.w + b.w + carry;
    return r;
}

void add_sample(inout FilmSum f, vec3 L) {
    f.r = add_fixed(f.r, to_fixed(L.r));
    f.g = add_fixed(f.g, to_fixed(L.g));
    f.b = add_fixed(f.b, to_fixed(L.b));
}

// Adds `count` samples whose sums are f to pixel `pixel`.
void accumulate(uint pixel, FilmSum f, uint count) {
    int k = int(ACCUM_UVEC4S_PER_PIXEL * pixel);
    imageStore(accum_texels, k, add_fixed(imageLoad(accum_texels, k), f.r));
    imageStore(accum_texels, k + 1, add_fixed(imageLoad(accum_texels, k + 1), f.g));
    imageStore(accum_texels, k + 2, add_fixed(imageLoad(accum_texels, k + 2), f.b));
    uvec4 n = imageLoad(accum_texels, k + 3);
    n.x += count;
    imageStore(accum_texels, k + 3, n);
}

// The samples this pixel holds so far.
uint samples_in(uint pixel) {
    return imageLoad(accum_texels, int(ACCUM_UVEC4S_PER_PIXEL * pixel + 3u)).x;
}

#endif
