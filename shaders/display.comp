// display.comp — the viewer's tone mapping: the accumulation's sum / count per pixel, times
// 2^exposure, clamped, sRGB-encoded and rounded exactly as host/image_io.cpp's to_srgb8 does (so
// a screenshot matches `drt render --png`), packed into the swapchain's byte order. A pixel with
// no sample yet (the first pass after a restart is split into bands of rows) shows the preview
// (a low-resolution accumulation) when there is one, else the nearest sampled pixel a few rows
// above or below it, else keeps what it showed before: a moving camera shows a coarse, then a
// full image, never black bands.
#version 460
#extension GL_GOOGLE_include_directive : require

#include "layout.h"

layout(local_size_x = WORKGROUP_SIZE_X, local_size_y = WORKGROUP_SIZE_Y, local_size_z = 1) in;
layout(push_constant) uniform Push { DisplayParams params; };
layout(std430, binding = DISPLAY_BINDING_ACCUM) readonly buffer Accum { uvec4 accum[]; };
layout(std430, binding = DISPLAY_BINDING_PIXELS) writeonly buffer Pixels { uint pixels[]; };
layout(std430, binding = DISPLAY_BINDING_PREVIEW) readonly buffer Preview { uvec4 preview[]; };

// The viewer renders partial passes in bands of WORKGROUP_SIZE_Y rows, in an interleaved order;
// a hole is filled from the same row of a band this many bands away at most. Further, the
// copy would smear a few rows over the whole image: the old pixel is kinder.
const uint FILL_BANDS = 4u;

uint to_srgb8(float linear) {
    float x = linear * params.scale;
    if (!(x > 0.0)) x = 0.0; // NaN and negatives to black
    x = min(x, 1.0);
    float s = x <= 0.0031308 ? 12.92 * x : 1.055 * pow(x, 1.0 / 2.4) - 0.055;
    return uint(floor(s * 255.0 + 0.5)); // std::lround for s >= 0
}

// A 128-bit fixed-point sum (film.glsl) as a float: close enough to show.
float fixed_to_float(uvec4 v) {
    return float(v.w) * 4294967296.0 + float(v.z) + float(v.y) * (1.0 / 4294967296.0) +
           float(v.x) * (1.0 / 18446744073709551616.0);
}

// (mean rgb, count) of accumulation pixel i.
vec4 pixel_of(uint i, bool of_preview) {
    uint k = ACCUM_UVEC4S_PER_PIXEL * i;
    uvec4 r = of_preview ? preview[k] : accum[k];
    uvec4 g = of_preview ? preview[k + 1u] : accum[k + 1u];
    uvec4 b = of_preview ? preview[k + 2u] : accum[k + 2u];
    uint n = of_preview ? preview[k + 3u].x : accum[k + 3u].x;
    if (n == 0u) return vec4(0.0);
    return vec4(vec3(fixed_to_float(r), fixed_to_float(g), fixed_to_float(b)) / float(n), float(n));
}

// (mean rgb, count) of pixel (x, y), or of the nearest sampled pixel in its column.
vec4 sampled(uint x, uint y) {
    vec4 s = pixel_of(y * params.width + x, false);
    if (s.w == 0.0 && params.preview_divisor != 0u) {
        uvec2 q = min(uvec2(x, y) / params.preview_divisor,
                      uvec2(params.preview_width - 1u, params.preview_height - 1u));
        s = pixel_of(q.y * params.preview_width + q.x, true);
    }
    for (uint k = 1u; s.w == 0.0 && k <= FILL_BANDS; ++k) {
        uint d = k * WORKGROUP_SIZE_Y;
        if (y >= d) s = pixel_of((y - d) * params.width + x, false);
        if (s.w == 0.0 && y + d < params.height) s = pixel_of((y + d) * params.width + x, false);
    }
    return s;
}

void main() {
    uvec2 px = gl_GlobalInvocationID.xy;
    if (px.x >= params.width || px.y >= params.height) return;
    vec4 s = sampled(px.x, px.y);
    if (s.w == 0.0) return; // keep the previous frame's pixel
    uvec3 c = uvec3(to_srgb8(s.x), to_srgb8(s.y), to_srgb8(s.z));
    if (params.swap_rb != 0u) c = c.bgr;
    pixels[px.y * params.width + px.x] = c.r | (c.g << 8u) | (c.b << 16u) | (255u << 24u);
}
