// merge.cpp — drt merge (app/merge.h): headers first (every partial of the same render, the
// coverage exact), then the pixels, one partial at a time in a fixed order (by range, then
// region), added into the frame's film; the image is written as drt render writes it.
#include "app/merge.h"

#include "app/stats.h"
#include "error.h"
#include "image/image_io.h"
#include "image/partial.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <map>
#include <set>
#include <tuple>

namespace drt {

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) {
    return std::chrono::duration<double>(Clock::now() - t).count();
}

// The order partials are added in: by range, then region, then name.
bool before(const Piece& a, const Piece& b) {
    return std::tie(a.range.begin, a.range.end, a.region.y0, a.region.x0, a.region.y1, a.region.x1,
                    a.name) < std::tie(b.range.begin, b.range.end, b.region.y0, b.region.x0,
                                       b.region.y1, b.region.x1, b.name);
}

// The first field in which `b` is of another render than `a`, empty if none.
std::string mismatch(const PartialInfo& a, const PartialInfo& b) {
    const auto fa = render_fields(a), fb = render_fields(b);
    for (size_t k = 0; k < fa.size(); ++k)
        if (fa[k].second != fb[k].second)
            return fa[k].first + " '" + fb[k].second + "', not '" + fa[k].second + "'";
    return {};
}

// Why a partial's pixels are not all its range's samples, empty when they are.
std::string unfinished(const Partial& p, const std::string& name) {
    const Region& r = p.info.region;
    for (uint32_t y = 0; y < r.height(); ++y)
        for (uint32_t x = 0; x < r.width(); ++x) {
            const uint32_t n = p.film[uint64_t(y) * r.width() + x].count.x;
            if (n != p.info.range.size())
                return name + " holds " + std::to_string(n) + " of its " +
                       std::to_string(p.info.range.size()) + " samples at pixel (" +
                       std::to_string(r.x0 + x) + ", " + std::to_string(r.y0 + y) +
                       "): it is unfinished (finish it with drt render --resume)";
        }
    return {};
}

} // namespace

std::vector<std::string> coverage_problems(const std::vector<Piece>& pieces, uint32_t width,
                                           uint32_t height, uint32_t spp) {
    // Cells: the frame cut along every region edge. Within a cell every pixel is covered by
    // the same pieces, so checking a cell's ranges checks its pixels.
    std::set<uint32_t> xs{0, width}, ys{0, height};
    for (const Piece& p : pieces) {
        xs.insert(p.region.x0), xs.insert(p.region.x1);
        ys.insert(p.region.y0), ys.insert(p.region.y1);
    }
    const std::vector<uint32_t> cx(xs.begin(), xs.end()), cy(ys.begin(), ys.end());
    if (uint64_t(cx.size()) * cy.size() > (1u << 22))
        throw Error("the partials' regions cut the frame into more than 2^22 cells");
    std::vector<const Piece*> sorted;
    for (const Piece& p : pieces)
        sorted.push_back(&p);
    std::sort(sorted.begin(), sorted.end(),
              [](const Piece* a, const Piece* b) { return a->range.begin < b->range.begin; });

    std::vector<std::string> problems;
    for (size_t j = 0; j + 1 < cy.size(); ++j) {
        // One row of cells, neighbours with the same problems joined into one region.
        std::string row_problem;
        uint32_t row_x0 = 0;
        auto flush = [&](uint32_t x1) {
            if (row_problem.empty()) return;
            const Region r{row_x0, cy[j], x1, cy[j + 1]};
            size_t at = 0;
            while ((at = row_problem.find("@R", at)) != std::string::npos)
                row_problem.replace(at, 2, r.str());
            problems.push_back(row_problem);
        };
        for (size_t i = 0; i + 1 < cx.size(); ++i) {
            const uint32_t x = cx[i], y = cy[j];
            std::string problem; // "@R" stands for the region, filled in when it is known
            uint32_t at = 0;
            const Piece* last = nullptr;
            for (const Piece* p : sorted) {
                const Region& r = p->region;
                if (x < r.x0 || x >= r.x1 || y < r.y0 || y >= r.y1) continue;
                if (p->range.begin > at)
                    problem += (problem.empty() ? "" : "; ") + std::string("samples ") +
                               SampleRange{at, p->range.begin}.str() + " of region @R are missing";
                else if (p->range.begin < at)
                    problem += (problem.empty() ? "" : "; ") + last->name + " and " + p->name +
                               " both hold samples " +
                               SampleRange{p->range.begin, std::min(at, p->range.end)}.str() +
                               " of region @R";
                if (p->range.end >= at) last = p;
                at = std::max(at, p->range.end);
            }
            if (at < spp)
                problem += (problem.empty() ? "" : "; ") + std::string("samples ") +
                           SampleRange{at, spp}.str() + " of region @R are missing";
            if (problem != row_problem) {
                flush(x);
                row_problem = problem;
                row_x0 = x;
            }
        }
        flush(width);
    }
    return problems;
}

int run_merge(const Options& o) {
    const auto t0 = Clock::now();
    if (!o.out.empty()) {
        namespace fs = std::filesystem;
        for (const std::string& f : {o.out, o.png, o.stats}) {
            fs::path dir = fs::path(f).parent_path();
            if (!f.empty() && !dir.empty() && !fs::is_directory(dir))
                throw Error("cannot write " + f + ": no directory " + dir.string());
        }
    }

    // Headers: what each partial is, and whether they make one render together.
    std::vector<PartialInfo> infos;
    std::vector<Piece> pieces;
    bool readable = true;
    for (const std::string& path : o.parts) {
        try {
            infos.push_back(read_partial_info(path));
            if (o.check) { // --check reads the pixels too: a checkpoint is not a piece yet
                const std::string why = unfinished(read_partial(path), path);
                if (!why.empty()) {
                    infos.pop_back();
                    throw Error(why);
                }
            }
        } catch (const Error& e) {
            if (!o.check) throw;
            std::printf("bad %s\n", path.c_str());
            std::fprintf(stderr, "drt: warning: %s\n", e.what());
            readable = false;
            continue;
        }
        const PartialInfo& i = infos.back();
        const std::string differs = mismatch(infos.front(), i);
        if (!differs.empty()) {
            if (!o.check)
                throw Error(path + " is a piece of another render than " + o.parts.front() +
                            ": its " + differs + " (merge joins the pieces of one render)");
            std::printf("mismatch %s\n", path.c_str());
            readable = false;
            infos.pop_back();
            continue;
        }
        pieces.push_back({i.range, i.region, path});
        if (o.check)
            std::printf("ok %s %s %s\n", i.range.str().c_str(), i.region.str().c_str(),
                        path.c_str());
    }
    if (infos.empty()) {
        std::printf("incomplete\n");
        return 1;
    }
    const PartialInfo& first = infos.front();
    std::vector<std::string> problems =
        coverage_problems(pieces, first.width, first.height, first.spp);
    if (o.check) {
        for (const std::string& p : problems)
            std::printf("problem %s\n", p.c_str());
        std::printf(problems.empty() && readable ? "complete\n" : "incomplete\n");
        return problems.empty() && readable ? 0 : 1;
    }
    if (!problems.empty()) {
        std::string line = "the partials do not make the whole render: " + problems[0];
        for (size_t k = 1; k < std::min<size_t>(problems.size(), 4); ++k)
            line += "; " + problems[k];
        if (problems.size() > 4) line += "; and " + std::to_string(problems.size() - 4) + " more";
        throw Error(line);
    }
    std::set<std::string> devices, versions;
    for (const PartialInfo& i : infos)
        devices.insert(i.device), versions.insert(i.version);
    if (devices.size() > 1 || versions.size() > 1)
        std::fprintf(stderr,
                     "drt: warning: the partials come from %zu devices and %zu builds of drt: the "
                     "image equals an unsplit render up to rounding, not bit for bit\n",
                     devices.size(), versions.size());

    // Pixels, in the fixed order, added into the frame.
    std::vector<size_t> order(pieces.size());
    for (size_t k = 0; k < order.size(); ++k)
        order[k] = k;
    std::sort(order.begin(), order.end(),
              [&](size_t a, size_t b) { return before(pieces[a], pieces[b]); });
    RenderStats st;
    std::vector<FilmPixel> frame(uint64_t(first.width) * first.height, FilmPixel{});
    for (size_t k : order) {
        const Piece& piece = pieces[k];
        Partial p = read_partial(piece.name);
        // The file may have changed since its header was read.
        if (!mismatch(first, p.info).empty() || p.info.range != piece.range ||
            p.info.region != piece.region)
            throw Error(piece.name + " changed while it was merged");
        const std::string why = unfinished(p, piece.name);
        if (!why.empty()) throw Error(why);
        const Region& r = p.info.region;
        for (uint32_t y = 0; y < r.height(); ++y)
            for (uint32_t x = 0; x < r.width(); ++x)
                add_pixel(frame[uint64_t(r.y0 + y) * first.width + r.x0 + x],
                          p.film[uint64_t(y) * r.width() + x]);
        st.seconds_render += p.info.seconds_render;
        st.primary_rays += p.info.primary_rays;
        st.rays_total += p.info.rays_total;
    }
    st.seconds_load = since(t0);

    auto t = Clock::now();
    Image image{first.width, first.height, mean_image(frame)};
    write_exr(o.out, image);
    if (!o.png.empty()) write_png(o.png, image, o.exposure);
    st.seconds_write = since(t);
    if (!o.stats.empty()) {
        st.width = first.width;
        st.height = first.height;
        st.spp = first.spp;
        st.sampler = first.sampler;
        for (const std::string& d : devices)
            st.device += (st.device.empty() ? "" : ", ") + d;
        st.pieces = uint32_t(pieces.size());
        st.seconds_total = since(t0);
        write_stats(o.stats, st);
    }
    return 0;
}

} // namespace drt
