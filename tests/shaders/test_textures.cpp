// Shader unit tests of shaders/textures.glsl against C++ references: texel addressing in the
// packed buffer (two images back to back), the three wrap modes on integer indices (negative
// and far ones included), nearest and bilinear filtering at random UVs under each wrap mode,
// and sRGB decoding before filtering.
#include "harness.h"
#include "test_layout.h"

#include "textures_spv.h"

#include <cmath>
#include <random>

namespace drt::test {
namespace {

int ref_wrap(int i, int n, uint32_t mode) {
    if (mode == gpu::TEXTURE_WRAP_CLAMP) return std::clamp(i, 0, n - 1);
    const int period = mode == gpu::TEXTURE_WRAP_MIRROR ? 2 * n : n;
    int k = ((i % period) + period) % period;
    if (mode == gpu::TEXTURE_WRAP_MIRROR && k >= n) k = period - 1 - k;
    return k;
}

double ref_srgb(double c) {
    return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
}

// Two images: A, 3 x 2, and B, 2 x 3, packed after it; textures 0-5 are A under each wrap
// mode, nearest and bilinear, texture 6 is B (repeat, bilinear).
struct Images {
    std::vector<uint32_t> texels;
    std::vector<gpu::TextureInfo> textures;
    glm::dvec4 texel(uint32_t t, int x, int y, bool srgb) const {
        const gpu::TextureInfo& info = textures[t];
        uint32_t v = texels[info.offset + uint32_t(y) * info.width + uint32_t(x)];
        glm::dvec4 c(v & 255, (v >> 8) & 255, (v >> 16) & 255, v >> 24);
        c /= 255.0;
        if (srgb) c = glm::dvec4(ref_srgb(c.x), ref_srgb(c.y), ref_srgb(c.z), c.w);
        return c;
    }
    glm::dvec4 sample(uint32_t t, glm::vec2 uv, bool srgb) const {
        const gpu::TextureInfo& info = textures[t];
        const int w = int(info.width), h = int(info.height);
        const uint32_t ws = info.flags & 3u, wt = (info.flags >> gpu::TEXTURE_WRAP_T_SHIFT) & 3u;
        glm::vec2 st = uv * glm::vec2(float(w), float(h));
        if (info.flags & gpu::TEXTURE_NEAREST)
            return texel(t, ref_wrap(int(std::floor(st.x)), w, ws),
                         ref_wrap(int(std::floor(st.y)), h, wt), srgb);
        st -= 0.5f;
        const glm::vec2 lo = glm::floor(st);
        const glm::dvec2 f = glm::dvec2(st - lo);
        const int x0 = int(lo.x), y0 = int(lo.y);
        auto at = [&](int x, int y) { return texel(t, ref_wrap(x, w, ws), ref_wrap(y, h, wt), srgb); };
        return glm::mix(glm::mix(at(x0, y0), at(x0 + 1, y0), f.x),
                        glm::mix(at(x0, y0 + 1), at(x0 + 1, y0 + 1), f.x), f.y);
    }
};

Images make_images() {
    Images im;
    std::mt19937 rng(3);
    for (int i = 0; i < 3 * 2 + 2 * 3; ++i) im.texels.push_back(uint32_t(rng()));
    for (uint32_t nearest : {0u, gpu::TEXTURE_NEAREST})
        for (uint32_t wrap : {gpu::TEXTURE_WRAP_REPEAT, gpu::TEXTURE_WRAP_CLAMP, gpu::TEXTURE_WRAP_MIRROR})
            im.textures.push_back({0, 3, 2, wrap | (wrap << gpu::TEXTURE_WRAP_T_SHIFT) | nearest});
    im.textures.push_back({6, 2, 3, gpu::TEXTURE_WRAP_REPEAT});
    return im;
}

FlatScene scene_of(const Images& im) {
    FlatScene flat = flatten(Scene{});
    flat.texels = im.texels;
    flat.textures = im.textures;
    return flat;
}

TEST(ShaderTextures, WrapModesMatchTheirDefinitions) {
    std::vector<gpu::TextureCase> cases;
    for (uint32_t mode : {gpu::TEXTURE_WRAP_REPEAT, gpu::TEXTURE_WRAP_CLAMP, gpu::TEXTURE_WRAP_MIRROR})
        for (int n : {1, 2, 3, 7})
            for (int i : {-1000001, -15, -8, -7, -4, -3, -2, -1, 0, 1, 2, 3, 4, 5, 6, 7, 13, 14, 999999})
                cases.push_back({glm::vec4(0), 1u, 0u, 0u, i, n, mode, 0u, 0u});
    auto results = run_cases<gpu::TextureResult>(DRT_SPIRV(textures_spv), cases, cases.size());
    for (size_t k = 0; k < cases.size(); ++k) {
        const auto& c = cases[k];
        EXPECT_EQ(int(results[k].value.x), ref_wrap(c.i, c.n, c.mode))
            << "i " << c.i << " n " << c.n << " mode " << c.mode;
    }
}

TEST(ShaderTextures, NearestAndBilinearSamplesMatchTheReference) {
    const Images im = make_images();
    const FlatScene flat = scene_of(im);
    std::mt19937 rng(11);
    std::uniform_real_distribution<float> u(-2.5f, 2.5f);
    std::vector<gpu::TextureCase> cases;
    for (uint32_t t = 0; t < im.textures.size(); ++t)
        for (int k = 0; k < 200; ++k) {
            glm::vec2 uv(u(rng), u(rng));
            // Nearest: stay clear of texel edges, where float rounding may pick either side.
            const glm::vec2 st = uv * glm::vec2(float(im.textures[t].width), float(im.textures[t].height));
            const glm::vec2 fr = st - glm::floor(st);
            if (glm::min(fr.x, fr.y) < 1e-3f || glm::max(fr.x, fr.y) > 1.0f - 1e-3f) continue;
            cases.push_back({glm::vec4(uv, 0, 0), 0u, t, uint32_t(k % 2), 0, 0, 0u, 0u, 0u});
        }
    auto results =
        run_cases<gpu::TextureResult>(DRT_SPIRV(textures_spv), cases, cases.size(), &flat);
    for (size_t k = 0; k < cases.size(); ++k) {
        const auto& c = cases[k];
        const glm::dvec4 want = im.sample(c.texture, glm::vec2(c.uv), c.srgb != 0);
        for (int ch = 0; ch < 4; ++ch)
            EXPECT_NEAR(results[k].value[ch], want[ch], 2e-5)
                << "texture " << c.texture << " uv " << c.uv.x << "," << c.uv.y << " srgb " << c.srgb
                << " channel " << ch;
    }
}

TEST(ShaderTextures, TexelCentresReturnTheTexelAndSrgbDecodes) {
    // At a texel's centre bilinear filtering is that texel alone; the second image's texels
    // start after the first's (offset 6).
    const Images im = make_images();
    const FlatScene flat = scene_of(im);
    std::vector<gpu::TextureCase> cases;
    for (int y = 0; y < 3; ++y)
        for (int x = 0; x < 2; ++x)
            for (uint32_t srgb : {0u, 1u})
                cases.push_back({glm::vec4((x + 0.5f) / 2.0f, (y + 0.5f) / 3.0f, 0, 0), 0u, 6u, srgb,
                                 x, y, 0u, 0u, 0u});
    auto results =
        run_cases<gpu::TextureResult>(DRT_SPIRV(textures_spv), cases, cases.size(), &flat);
    for (size_t k = 0; k < cases.size(); ++k) {
        const auto& c = cases[k];
        const glm::dvec4 want = im.texel(6, c.i, c.n, c.srgb != 0);
        for (int ch = 0; ch < 4; ++ch) EXPECT_NEAR(results[k].value[ch], want[ch], 1e-6);
    }
    // sRGB 0.5 (byte 128 of 255 is 0.50196) decodes to 0.21586.
    EXPECT_NEAR(ref_srgb(128.0 / 255.0), 0.2158605, 1e-6);
}

} // namespace
} // namespace drt::test
