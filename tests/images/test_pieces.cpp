// Pieces of a render (README "Rendering on a cluster"), in process: sample ranges and regions
// rendered by separate Renderers, their films added with add_pixel, equal the unsplit film
// word for word, for every sampler that splits that way (the adaptive sampler by regions
// only); a render stopped between passes and continued from its film ends with the same
// words as one never stopped.
#include "images/helpers.h"

#include "render/film.h"
#include "scene/gltf.h"

#include <cstring>
#include <map>

namespace drt::test {
namespace {

// The default scene (area light, metal, glass, thin lens, motion) small: every feature bit.
const Scene& scene() {
    static Scene s = load_gltf(std::string(DRT_SCENES) + "/default.gltf");
    return s;
}
const FlatScene& flat() {
    static FlatScene f = flatten(scene());
    return f;
}

RenderSettings settings(uint32_t sampler, uint32_t spp) {
    RenderSettings rs;
    rs.width = 37; // not a multiple of the 8 x 8 workgroup: partial groups at every edge
    rs.height = 21;
    rs.spp = spp;
    rs.sampler = sampler;
    rs.max_bounces = 3;
    rs.seed = 7;
    rs.adaptive =
        AdaptiveSettings{0.1f, 2, 1400}; // bands of 2 cell rows: a region starts inside one
    return rs;
}

std::vector<FilmPixel> render_film(RenderSettings rs, uint32_t samples) {
    std::unique_ptr<Renderer> r = make_renderer(context(), scene(), flat(), rs);
    r->render(samples);
    EXPECT_EQ(r->samples_done(), rs.first_sample + samples);
    EXPECT_EQ(vk::Context::validation_messages(), 0);
    return r->film();
}

// Adds a region's film into the frame's at its place.
void add_at(std::vector<FilmPixel>& frame, uint32_t width, const Region& r,
            const std::vector<FilmPixel>& piece) {
    ASSERT_EQ(piece.size(), r.pixels());
    for (uint32_t y = 0; y < r.height(); ++y)
        for (uint32_t x = 0; x < r.width(); ++x)
            add_pixel(frame[size_t(r.y0 + y) * width + r.x0 + x], piece[size_t(y) * r.width() + x]);
}

void expect_same_words(const std::vector<FilmPixel>& a, const std::vector<FilmPixel>& b) {
    ASSERT_EQ(a.size(), b.size());
    size_t differ = 0;
    for (size_t i = 0; i < a.size(); ++i)
        differ += std::memcmp(&a[i], &b[i], sizeof(FilmPixel)) != 0;
    EXPECT_EQ(differ, 0u) << "pixels whose words differ";
}

// The unsplit render's film, once per sampler.
const std::vector<FilmPixel>& unsplit(uint32_t sampler, uint32_t spp) {
    static std::map<uint32_t, std::vector<FilmPixel>> films;
    auto [it, fresh] = films.try_emplace(sampler);
    if (fresh) it->second = render_film(settings(sampler, spp), spp);
    return it->second;
}

struct Case {
    const char* name;
    uint32_t sampler;
    uint32_t spp;
};

class Pieces : public ::testing::TestWithParam<Case> {};
using Ranges = Pieces; // the adaptive sampler splits by regions only

TEST_P(Ranges, SampleRangesAddUpToTheUnsplitFilm) {
    const Case c = GetParam();
    RenderSettings rs = settings(c.sampler, c.spp);
    const std::vector<FilmPixel>& whole = unsplit(c.sampler, c.spp);
    std::vector<FilmPixel> sum(whole.size(), FilmPixel{});
    // Uneven ranges, added out of order: integer sums do not care.
    const uint32_t cuts[][2] = {{c.spp / 3, c.spp}, {0, 1}, {1, c.spp / 3}};
    for (const auto& range : cuts) {
        RenderSettings piece = rs;
        piece.first_sample = range[0];
        std::vector<FilmPixel> f = render_film(piece, range[1] - range[0]);
        for (const FilmPixel& p : f)
            ASSERT_EQ(p.count.x, range[1] - range[0]);
        for (size_t i = 0; i < f.size(); ++i)
            add_pixel(sum[i], f[i]);
    }
    expect_same_words(sum, whole);
}

TEST_P(Pieces, RegionsAddUpToTheUnsplitFilm) {
    const Case c = GetParam();
    RenderSettings rs = settings(c.sampler, c.spp);
    const std::vector<FilmPixel>& whole = unsplit(c.sampler, c.spp);
    std::vector<FilmPixel> sum(whole.size(), FilmPixel{});
    // Edges off the workgroup grid and inside the adaptive bands.
    const Region regions[] = {{0, 0, 13, 5}, {13, 0, 37, 5}, {0, 5, 37, 21}};
    for (const Region& r : regions) {
        RenderSettings piece = rs;
        piece.region = r;
        add_at(sum, rs.width, r, render_film(piece, c.spp));
    }
    expect_same_words(sum, whole);
}

TEST_P(Pieces, AStoppedRenderContinuedFromItsFilmEndsWithTheSameWords) {
    const Case c = GetParam();
    RenderSettings rs = settings(c.sampler, c.spp);
    rs.region = Region{3, 2, 30, 19};
    rs.first_sample = c.sampler == gpu::SAMPLER_ADAPTIVE ? 0 : 1;
    const uint32_t samples = c.spp - rs.first_sample;
    std::vector<FilmPixel> whole = render_film(rs, samples);

    std::unique_ptr<Renderer> first = make_renderer(context(), scene(), flat(), rs);
    first->render(samples, {}, [] { return true; }); // stops after its first pass
    ASSERT_LT(first->samples_done(), c.spp);
    std::vector<FilmPixel> checkpoint = first->film();
    first.reset();

    std::unique_ptr<Renderer> second = make_renderer(context(), scene(), flat(), rs);
    second->load_film(checkpoint);
    const uint32_t resumed_at = second->samples_done();
    EXPECT_GT(resumed_at, rs.first_sample);
    second->render(c.spp - resumed_at);
    EXPECT_EQ(second->samples_done(), c.spp);
    expect_same_words(second->film(), whole);
}

const Case random_case{"random", gpu::SAMPLER_RANDOM, 7};
const Case regular_case{"regular", gpu::SAMPLER_REGULAR, 9};
const Case jittered_case{"jittered", gpu::SAMPLER_JITTERED, 6};
const Case sobol_case{"sobol", gpu::SAMPLER_SOBOL, 8};
const Case adaptive_case{"adaptive", gpu::SAMPLER_ADAPTIVE, 2}; // unshifted and shifted
std::string case_name(const ::testing::TestParamInfo<Case>& info) {
    return info.param.name;
}

INSTANTIATE_TEST_SUITE_P(Samplers, Ranges,
                         ::testing::Values(random_case, regular_case, jittered_case, sobol_case),
                         case_name);
INSTANTIATE_TEST_SUITE_P(Samplers, Pieces,
                         ::testing::Values(random_case, regular_case, jittered_case, sobol_case,
                                           adaptive_case),
                         case_name);

TEST(Pieces, ARegionOutsideTheFrameIsRefused) {
    RenderSettings rs = settings(gpu::SAMPLER_JITTERED, 4);
    for (Region r : {Region{0, 0, 38, 21}, Region{5, 0, 5, 21}, Region{0, 10, 37, 22}}) {
        rs.region = r;
        EXPECT_THROW(make_renderer(context(), scene(), flat(), rs), Error) << r.str();
    }
}

} // namespace
} // namespace drt::test
