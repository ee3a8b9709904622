// display.comp — the viewer's tone mapping: the accumulation's sum / count per pixel, times
// 2^exposure, clamped, sRGB-encoded and rounded exactly as host/image_io.cpp's to_srgb8 does (so
// a screenshot matches `drt render --png`), packed into the swapchain's byte order. A pixel with
// no sample yet (the first pass after a restart is split into bands of rows) shows the nearest
// sampled pixel above or below it, so a moving camera shows a coarse image instead of black.
#version 460
#extension GL_GOOGLE_include_directive : require

#include "layout.h"

layout(local_size_x = WORKGROUP_SIZE_X, local_size_y = WORKGROUP_SIZE_Y, local_size_z = 1) in;
layout(push_constant) uniform Push { DisplayParams params; };
layout(std430, binding = DISPLAY_BINDING_ACCUM) readonly buffer Accum { vec4 accum[]; };
layout(std430, binding = DISPLAY_BINDING_PIXELS) writeonly buffer Pixels { uint pixels[]; };

// The viewer renders partial passes in bands of WORKGROUP_SIZE_Y rows; a hole is filled from
// the same row of a band this many bands away at most (512 rows: any image the first frame
// after a restart covers at least sparsely).
const uint FILL_BANDS = 64u;

uint to_srgb8(float linear) {
    float x = linear * params.scale;
    if (!(x > 0.0)) x = 0.0; // NaN and negatives to black
    x = min(x, 1.0);
    float s = x <= 0.0031308 ? 12.92 * x : 1.055 * pow(x, 1.0 / 2.4) - 0.055;
    return uint(floor(s * 255.0 + 0.5)); // std::lround for s >= 0
}

// (sum rgb, count) of pixel (x, y), or of the nearest sampled pixel in its column.
vec4 sampled(uint x, uint y) {
    vec4 s = accum[2u * (y * params.width + x)];
    for (uint k = 1u; s.w == 0.0 && k <= FILL_BANDS; ++k) {
        uint d = k * WORKGROUP_SIZE_Y;
        if (y >= d) s = accum[2u * ((y - d) * params.width + x)];
        if (s.w == 0.0 && y + d < params.height) s = accum[2u * ((y + d) * params.width + x)];
    }
    return s;
}

void main() {
    uvec2 px = gl_GlobalInvocationID.xy;
    if (px.x >= params.width || px.y >= params.height) return;
    vec4 s = sampled(px.x, px.y);
    float n = s.w > 0.0 ? s.w : 1.0;
    uvec3 c = uvec3(to_srgb8(s.x / n), to_srgb8(s.y / n), to_srgb8(s.z / n));
    if (params.swap_rb != 0u) c = c.bgr;
    pixels[px.y * params.width + px.x] = c.r | (c.g << 8u) | (c.b << 16u) | (255u << 24u);
}
