// textures.comp — test kernel: shaders/textures.glsl's sampling and wrapping, one case per
// invocation.
#version 460
#extension GL_GOOGLE_include_directive : require
#include "bindings.glsl"
#include "textures.glsl"
#include "test_layout.h"

layout(local_size_x = 64) in;
layout(push_constant) uniform Push { uint count; };
layout(std430, binding = BINDING_COUNT) readonly buffer Cases { TextureCase cases[]; };
layout(std430, binding = BINDING_COUNT + 1) writeonly buffer Results { TextureResult results[]; };

void main() {
    load_globals();
    uint i = gl_GlobalInvocationID.x;
    if (i >= count) return;
    TextureCase c = cases[i];
    if (c.kind == 0u)
        results[i].value = sample_texture(c.texture, c.uv.xy, c.srgb != 0u);
    else
        results[i].value = vec4(float(wrap_texel(c.i, c.n, c.mode)), 0.0, 0.0, 0.0);
}
