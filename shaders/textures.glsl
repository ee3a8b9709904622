// textures.glsl — glTF textures (glTF 2.0 spec 3.8, 3.9; docs/conventions.md, "Textures"),
// sampled from the packed RGBA8 texels that host/render/textures.cpp uploads: wrap modes
// REPEAT, MIRRORED_REPEAT and CLAMP_TO_EDGE on texel indices, nearest or bilinear filtering
// (no mipmaps: the path tracer's many samples a pixel filter the texture over the pixel
// footprint), sRGB decoded per texel before filtering as a GPU's sRGB formats do. What a
// surface's textures do to its material, the normal map's tangent frame, and the alpha that
// MASK and BLEND cut holes with are here too. Everything is compiled in only under
// HAS_TEXTURES, HAS_NORMAL_MAPS and HAS_ALPHA (bindings.glsl), which scene_features() sets.
#ifndef DRT_TEXTURES_GLSL
#define DRT_TEXTURES_GLSL

#include "bindings.glsl"
#include "rng.glsl"

// IEC 61966-2-1 sRGB decoding (the transfer function glTF names for base colour and emissive).
vec3 srgb_to_linear(vec3 c) {
    bvec3 low = lessThanEqual(c, vec3(0.04045));
    return mix(pow((c + 0.055) / 1.055, vec3(2.4)), c / 12.92, low);
}

// Texel index i of a row or column of n texels under a wrap mode (OpenGL 4.6, 8.14.2: REPEAT
// takes i mod n, MIRRORED_REPEAT mirrors every other period, CLAMP_TO_EDGE clamps). GLSL's %
// is undefined for negative operands, so the period is taken with floor division, and the
// result is clamped so that no input (huge or NaN coordinates) can read outside the image.
int wrap_texel(int i, int n, uint mode) {
    if (mode == TEXTURE_WRAP_CLAMP) return clamp(i, 0, n - 1);
    int period = mode == TEXTURE_WRAP_MIRROR ? 2 * n : n;
    int k = i - period * int(floor(float(i) / float(period)));
    k = k < 0 ? k + period : (k >= period ? k - period : k);
    if (mode == TEXTURE_WRAP_MIRROR && k >= n) k = period - 1 - k;
    return clamp(k, 0, n - 1);
}

vec4 fetch_texel(TextureInfo t, int x, int y, bool srgb) {
    vec4 c = image_texel(t.offset + uint(y) * t.width + uint(x));
    if (srgb) c.rgb = srgb_to_linear(c.rgb);
    return c;
}

// Texture `index` at uv (glTF: (0, 0) is the first texel of the first row, the top left of
// the image; texel (x, y) covers [x, x + 1) / width). Bilinear: the four texels around
// uv * size - 0.5, each wrapped on its own.
vec4 sample_texture(uint index, vec2 uv, bool srgb) {
    TextureInfo t = texture_at(index);
    int w = int(t.width);
    int h = int(t.height);
    uint wrap_s = t.flags & 3u;
    uint wrap_t = (t.flags >> TEXTURE_WRAP_T_SHIFT) & 3u;
    // Bounded so that the integer conversions below cannot overflow.
    vec2 st = clamp(uv * vec2(w, h), vec2(-8388608.0), vec2(8388608.0));
    if ((t.flags & TEXTURE_NEAREST) != 0u) {
        ivec2 i = ivec2(floor(st));
        return fetch_texel(t, wrap_texel(i.x, w, wrap_s), wrap_texel(i.y, h, wrap_t), srgb);
    }
    st -= 0.5;
    vec2 lo = floor(st);
    vec2 f = st - lo;
    ivec2 i = ivec2(lo);
    int x0 = wrap_texel(i.x, w, wrap_s);
    int x1 = wrap_texel(i.x + 1, w, wrap_s);
    int y0 = wrap_texel(i.y, h, wrap_t);
    int y1 = wrap_texel(i.y + 1, h, wrap_t);
    vec4 top = mix(fetch_texel(t, x0, y0, srgb), fetch_texel(t, x1, y0, srgb), f.x);
    vec4 bottom = mix(fetch_texel(t, x0, y1, srgb), fetch_texel(t, x1, y1, srgb), f.x);
    return mix(top, bottom, f.y);
}

// A slot's texture coordinates: its TEXCOORD set through KHR_texture_transform's matrix.
vec2 slot_uv(TextureSlot s, vec4 uv) {
    vec3 h = vec3(s.texcoord == 0u ? uv.xy : uv.zw, 1.0);
    return vec2(dot(s.u_row, h), dot(s.v_row, h));
}

vec4 sample_slot(TextureSlot s, vec4 uv, bool srgb) {
    return sample_texture(s.texture, slot_uv(s, uv), srgb);
}

// A triangle's attributes at barycentrics (b1, b2) of corners 1 and 2: uv = (TEXCOORD_0,
// TEXCOORD_1), color = COLOR_0.
struct SurfaceAttributes {
    vec4 uv;
    vec4 color;
};

vec4 interpolate_attribute(uint prim, uint kind, vec2 bary) {
    float b0 = 1.0 - bary.x - bary.y;
    return b0 * attribute_at(kind, prim, 0u) + bary.x * attribute_at(kind, prim, 1u) +
           bary.y * attribute_at(kind, prim, 2u);
}

SurfaceAttributes attributes_at(uint prim, vec2 bary) {
    return SurfaceAttributes(interpolate_attribute(prim, ATTRIBUTE_UV, bary),
                             interpolate_attribute(prim, ATTRIBUTE_COLOR, bary));
}

// The material at a textured triangle's point (glTF 2.0 spec 3.9.2): base colour = factor x
// COLOR_0 x texture (rgb sRGB-decoded, alpha linear), roughness x G and metallic x B of the
// metallic-roughness texture, emission x the emissive texture (sRGB).
void apply_textures(inout Material m, uint material, SurfaceAttributes a) {
    m.base_color *= a.color;
    TextureSlot s = texture_slot(material, SLOT_BASE_COLOR);
    if (s.texture != NONE) m.base_color *= sample_slot(s, a.uv, true);
    s = texture_slot(material, SLOT_METALLIC_ROUGHNESS);
    if (s.texture != NONE) {
        vec4 mr = sample_slot(s, a.uv, false);
        m.roughness *= mr.g;
        m.metallic *= mr.b;
    }
    s = texture_slot(material, SLOT_EMISSIVE);
    if (s.texture != NONE) m.emission.rgb *= sample_slot(s, a.uv, true).rgb;
}

// The emissive texture's factor at a point of triangle `prim` (1 without one): next-event
// estimation picks emitters by their factor's power and places points uniformly, then
// evaluates the texture at the point it placed, so its estimate stays unbiased (the pdf is
// positive wherever the factor is; the texture only scales the radiance found there).
vec3 emissive_texture_at(uint material, uint prim, vec2 bary) {
    TextureSlot s = texture_slot(material, SLOT_EMISSIVE);
    if (s.texture == NONE) return vec3(1.0);
    return sample_slot(s, interpolate_attribute(prim, ATTRIBUTE_UV, bary), true).rgb;
}

// The interpolated tangent (xyz not normalised, w the handedness), zero when it has none.
vec4 tangent_at(uint prim, vec2 bary) {
    return interpolate_attribute(prim, ATTRIBUTE_TANGENT, bary);
}

// The normal map's normal (glTF 2.0 spec 3.9.3, normalTexture): the texel's rgb x 2 - 1, x and
// y scaled by `scale`, in the frame (T, B, N) with T the tangent made orthogonal to the shading
// normal n (Gram-Schmidt) and B = (N x T) x handedness. n is unit; returns n itself where the
// tangent is missing or parallel to it.
vec3 mapped_normal(vec3 n, vec4 tangent, vec3 texel, float scale) {
    vec3 t = tangent.xyz - n * dot(n, tangent.xyz);
    float len = length(t);
    if (!(len > 1e-12)) return n;
    t /= len;
    vec3 b = cross(n, t) * (tangent.w < 0.0 ? -1.0 : 1.0);
    vec3 m = texel * 2.0 - 1.0;
    m.xy *= scale;
    vec3 p = t * m.x + b * m.y + n * m.z;
    float lp = length(p);
    return lp > 0.0 ? p / lp : n;
}

// Coverage of a MASK or BLEND triangle at a point: baseColorFactor's alpha x COLOR_0's x the
// base colour texture's (glTF 2.0 spec 3.9.4). `base_alpha` is the factor's.
float surface_alpha(uint material, uint prim, vec2 bary, float base_alpha) {
    float a = base_alpha;
    if (HAS_TEXTURES) {
        SurfaceAttributes at = attributes_at(prim, bary);
        a *= at.color.a;
        TextureSlot s = texture_slot(material, SLOT_BASE_COLOR);
        if (s.texture != NONE) a *= sample_slot(s, at.uv, false).a;
    }
    return a;
}

// The decision for coverage a (material texel 3 in d): below the cutoff under MASK, a coin
// keyed by `key` and the ray under BLEND.
bool alpha_decides_hole(uvec4 d, float a, uint key, vec3 origin, vec3 dir) {
    if ((d.x & MATERIAL_ALPHA_MASK) != 0u) return a < uintBitsToFloat(d.y);
    uvec3 o = floatBitsToUint(origin);
    uvec3 v = floatBitsToUint(dir);
    float u = uint_to_unit(hash4(o.x ^ v.y, o.y ^ v.z, o.z ^ v.x, key));
    return u >= a;
}

// Whether a ray passes through triangle `prim` at bary (the alpha test of every ray, shadow
// rays included). MASK: a hole where the alpha is below alphaCutoff. BLEND: stochastic
// transparency (Enderton et al., "Stochastic Transparency", 2010): the ray passes with
// probability 1 - alpha, so the expected image is alpha x the surface + (1 - alpha) x what is
// behind it: unbiased. The coin is a hash of the ray and the primitive, not of the sampler's
// stream, so a ray's answer does not depend on which nodes traversal visits, and images stay
// deterministic. OPAQUE: never.
bool alpha_hole(uint material, uint prim, vec2 bary, vec3 origin, vec3 dir) {
    uvec4 d = DRT_TEXEL(material_texels, MATERIAL_TEXELS, material, 3u);
    if ((d.x & (MATERIAL_ALPHA_MASK | MATERIAL_ALPHA_BLEND)) == 0u) return false;
    float base_alpha = uintBitsToFloat(DRT_TEXEL(material_texels, MATERIAL_TEXELS, material, 0u).w);
    return alpha_decides_hole(d, surface_alpha(material, prim, bary, base_alpha), prim, origin,
                              dir);
}

// The same test for a ray's first or `second` crossing of a sphere, each on a coin of its own.
// Spheres take no textures, so their coverage is the factor's alpha. A MASK sphere below its
// cutoff is not loaded at all (host/scene/spheres.cpp): every ray would pass it. The second
// crossing's key differs from the first's in its low bits, which pcg4d's multiplies carry
// upward into every bit (a top bit alone barely moves the hash: the two coins were correlated,
// 0.66 for 0.7); bit 30 set keeps it off every primitive's own key (ids are below 2^26).
bool sphere_alpha_hole(uint material, uint prim, bool second, vec3 origin, vec3 dir) {
    uvec4 d = DRT_TEXEL(material_texels, MATERIAL_TEXELS, material, 3u);
    if ((d.x & (MATERIAL_ALPHA_MASK | MATERIAL_ALPHA_BLEND)) == 0u) return false;
    float a = uintBitsToFloat(DRT_TEXEL(material_texels, MATERIAL_TEXELS, material, 0u).w);
    return alpha_decides_hole(d, a, second ? prim ^ 0x5bd1e995u : prim, origin, dir);
}

// What a point of an emitter contributes to next-event estimation beyond its emission: its
// coverage (MASK: 0 or 1; BLEND: alpha, the probability that a ray meets it there).
float emitter_coverage(uint material, uint prim, vec2 bary) {
    uvec4 d = DRT_TEXEL(material_texels, MATERIAL_TEXELS, material, 3u);
    if ((d.x & (MATERIAL_ALPHA_MASK | MATERIAL_ALPHA_BLEND)) == 0u) return 1.0;
    float base_alpha = uintBitsToFloat(DRT_TEXEL(material_texels, MATERIAL_TEXELS, material, 0u).w);
    float a = surface_alpha(material, prim, bary, base_alpha);
    if ((d.x & MATERIAL_ALPHA_MASK) != 0u) return a < uintBitsToFloat(d.y) ? 0.0 : 1.0;
    return a;
}

// A sphere light's coverage: BLEND's alpha (the probability that a ray from outside meets its
// near side, or one from inside the side it aims at), 1 otherwise.
float sphere_coverage(uint material) {
    uvec4 d = DRT_TEXEL(material_texels, MATERIAL_TEXELS, material, 3u);
    if ((d.x & MATERIAL_ALPHA_BLEND) == 0u) return 1.0;
    return uintBitsToFloat(DRT_TEXEL(material_texels, MATERIAL_TEXELS, material, 0u).w);
}

#endif
