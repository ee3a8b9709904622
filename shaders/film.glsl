// film.glsl — the accumulation buffer both render kernels add their samples to (layout.h,
// ACCUM_VEC4S_PER_PIXEL): per pixel the sum of its samples' radiance and their count, and a
// Kahan compensation, so the mean stays exact to float precision over 10^5 samples and more
// (Kahan 1965; Higham, "Accuracy and Stability of Numerical Algorithms", 4.3). The pixel
// filter is the box: the image is sum / count (host/render/renderer.cpp divides).
#ifndef DRT_FILM_GLSL
#define DRT_FILM_GLSL

#include "bindings.glsl"

// Compensated add of x (rgb, count) into pixel `pixel`. `precise` forbids the reassociation
// that would cancel the compensation.
void accumulate(uint pixel, vec4 x) {
    uint k = ACCUM_VEC4S_PER_PIXEL * pixel;
    precise vec4 sum = accum[k];
    precise vec4 c = accum[k + 1u];
    precise vec4 y = x - c;
    precise vec4 t = sum + y;
    c = (t - sum) - y;
    accum[k] = t;
    accum[k + 1u] = c;
}

// The samples this pixel holds so far.
uint samples_in(uint pixel) { return uint(accum[ACCUM_VEC4S_PER_PIXEL * pixel].w); }

#endif
