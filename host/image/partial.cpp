// partial.cpp — the partial render file as OpenEXR (partial.h): the display window is the
// frame, the data window the region; channels sum.R0..3, sum.G0..3, sum.B0..3 (UINT, word 0
// the least significant of the 128-bit sum in units of 2^-64) and count (UINT) are the film's
// words as the device left them; R, G, B, A (FLOAT) the mean, for viewers only (the reader
// never trusts it); drt.* string attributes the rest, drt.film_hash a checksum of the words.
// Reading checks everything before use.
#include "image/partial.h"

#include "app/options.h"
#include "error.h"
#include "image/image_io.h"

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfIO.h>
#include <ImfInputFile.h>
#include <ImfOutputFile.h>
#include <ImfStdIO.h>
#include <ImfStringAttribute.h>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <optional>
#include <stdexcept>

namespace drt {

namespace {

constexpr const char* FORMAT = "drt-partial 1";
constexpr size_t MAX_STRING = 4096; // any attribute's value, in bytes

const char* const WORD_CHANNELS[12] = {"sum.R0", "sum.R1", "sum.R2", "sum.R3", "sum.G0", "sum.G1",
                                       "sum.G2", "sum.G3", "sum.B0", "sum.B1", "sum.B2", "sum.B3"};
constexpr const char* COUNT_CHANNEL = "count";
const char* const MEAN_CHANNELS[4] = {"R", "G", "B", "A"};

// A value as it may be quoted in an error line: printable ASCII, at most 60 characters.
std::string shown(const std::string& s) {
    std::string q;
    for (char c : s.substr(0, 60))
        q += (c >= 0x20 && c < 0x7f) ? c : '?';
    return "'" + q + (s.size() > 60 ? "...'" : "'");
}

// An exception's text as the one printable line drt's errors are: OpenEXR quotes names from
// the file in its messages, bytes and newlines included (fuzz_partial found one). Other bytes
// become '?', and the line ends after 300 characters.
std::string one_line(const char* what) {
    std::string q;
    for (const char* c = what; *c && q.size() < 300; ++c) {
        const unsigned char u = static_cast<unsigned char>(*c);
        q += (u == '\n' || u == '\r' || u == '\t') ? ' ' : (u >= 0x20 && u < 0x7f) ? *c : '?';
    }
    if (*what && std::strlen(what) > 300) q += "...";
    while (!q.empty() && q.back() == ' ')
        q.pop_back();
    return q;
}

bool printable(const std::string& s) {
    return std::all_of(s.begin(), s.end(), [](char c) { return c >= 0x20 && c < 0x7f; });
}

std::optional<uint64_t> parse_u64(const std::string& s) {
    if (s.empty() || s.size() > 20) return std::nullopt;
    uint64_t v = 0;
    for (char c : s) {
        if (c < '0' || c > '9') return std::nullopt;
        uint64_t d = uint64_t(c - '0');
        if (v > (UINT64_MAX - d) / 10) return std::nullopt;
        v = v * 10 + d;
    }
    return v;
}

std::optional<uint32_t> parse_u32(const std::string& s) {
    auto v = parse_u64(s);
    if (!v || *v > UINT32_MAX) return std::nullopt;
    return uint32_t(*v);
}

// Splits "a<sep>b<sep>..." into exactly n parts.
std::optional<std::vector<std::string>> split(const std::string& s, char sep, size_t n) {
    std::vector<std::string> parts(1);
    for (char c : s) {
        if (c == sep)
            parts.emplace_back();
        else
            parts.back() += c;
    }
    if (parts.size() != n) return std::nullopt;
    return parts;
}

bool is_hex16(const std::string& s) {
    return s.size() == 16 && std::all_of(s.begin(), s.end(), [](char c) {
               return (c >= '0' && c <= '9') || (c >= 'a' && c <= 'f');
           });
}

// The attributes of a header, read one by one with the file's name in every error.
class Attributes {
  public:
    Attributes(const Imf::Header& h, const std::string& name) : h_(h), name_(name) {}

    std::string text(const char* key) const {
        const std::string full = std::string("drt.") + key;
        const auto* a = h_.findTypedAttribute<Imf::StringAttribute>(full.c_str());
        if (!a) fail("has no string attribute " + full);
        const std::string& v = a->value();
        if (v.size() > MAX_STRING || !printable(v))
            fail("has an unreadable " + full + " (" + std::to_string(v.size()) +
                 " bytes, printable ASCII up to " + std::to_string(MAX_STRING) + " expected)");
        return v;
    }
    uint32_t number(const char* key, uint32_t lo, uint32_t hi) const {
        std::string v = text(key);
        auto n = parse_u32(v);
        if (!n || *n < lo || *n > hi)
            fail("has drt." + std::string(key) + " " + shown(v) + ", not a whole number in [" +
                 std::to_string(lo) + ", " + std::to_string(hi) + "]");
        return *n;
    }
    uint64_t count(const char* key) const {
        std::string v = text(key);
        auto n = parse_u64(v);
        if (!n) fail("has drt." + std::string(key) + " " + shown(v) + ", not a count");
        return *n;
    }
    [[noreturn]] void fail(const std::string& what) const {
        throw Error(name_ + " " + what + " (not a drt partial, or a damaged one)");
    }

  private:
    const Imf::Header& h_;
    const std::string& name_;
};

// An input stream over bytes in memory (for fuzzing, and for tests of damaged files).
class MemoryStream : public Imf::IStream {
  public:
    MemoryStream(const void* data, size_t size, const std::string& name)
        : Imf::IStream(name.c_str()), data_(static_cast<const char*>(data)), size_(size) {}
    bool read(char c[], int n) override {
        if (n < 0 || uint64_t(n) > size_ - pos_) throw std::out_of_range("unexpected end of file");
        std::memcpy(c, data_ + pos_, size_t(n));
        pos_ += size_t(n);
        return pos_ < size_;
    }
    uint64_t tellg() override { return pos_; }
    void seekg(uint64_t pos) override {
        if (pos > size_) throw std::out_of_range("seek past the end of the file");
        pos_ = size_t(pos);
    }

  private:
    const char* data_;
    size_t size_;
    size_t pos_ = 0;
};

// FNV-1a (64-bit) over the film's 32-bit words in order, a word at a time: EXR has no
// checksum, and a partial crosses machines, so damage to the words is caught on reading.
std::string film_hash(const std::vector<FilmPixel>& film) {
    uint64_t h = 0xcbf29ce484222325ull;
    for (const FilmPixel& p : film) {
        for (int c = 0; c < 3; ++c)
            for (int w = 0; w < 4; ++w)
                h = (h ^ p.sum[c][w]) * 0x100000001b3ull;
        h = (h ^ p.count.x) * 0x100000001b3ull;
    }
    char s[17];
    std::snprintf(s, sizeof s, "%016llx", static_cast<unsigned long long>(h));
    return s;
}

void insert_film_slices(Imf::FrameBuffer& fb, std::vector<FilmPixel>& film,
                        const Imath::Box2i& window) {
    const size_t px = sizeof(FilmPixel);
    const size_t row = px * size_t(window.max.x - window.min.x + 1);
    for (int c = 0; c < 3; ++c)
        for (int w = 0; w < 4; ++w)
            fb.insert(WORD_CHANNELS[4 * c + w],
                      Imf::Slice::Make(Imf::UINT, &film[0].sum[c][w], window, px, row));
    fb.insert(COUNT_CHANNEL, Imf::Slice::Make(Imf::UINT, &film[0].count.x, window, px, row));
}

Partial read_stream(Imf::IStream& stream, uint64_t bytes, const std::string& name,
                    const PartialLimits& limits, bool pixels = true) {
    // Limits OpenEXR checks while it reads the header, before it allocates by it.
    Imf::Header::setMaxImageSize(int(MAX_IMAGE_SIZE), int(MAX_IMAGE_SIZE));
    Imf::Header::setMaxTileSize(int(MAX_IMAGE_SIZE), int(MAX_IMAGE_SIZE));
    Imf::InputFile file(stream);
    const Imf::Header& h = file.header();
    Attributes a(h, name);
    const auto* format = h.findTypedAttribute<Imf::StringAttribute>("drt.format");
    if (!format) throw Error(name + " is not a drt partial (no drt.format attribute)");
    if (format->value() != FORMAT)
        throw Error(name + " is a partial of format " + shown(format->value()) +
                    ", this drt reads '" + FORMAT + "'");

    Partial p;
    PartialInfo& i = p.info;
    i.scene_hash = a.text("scene_hash");
    if (!is_hex16(i.scene_hash))
        a.fail("has drt.scene_hash " + shown(i.scene_hash) + ", not 16 hex digits");
    i.width = a.number("width", 1, MAX_IMAGE_SIZE);
    i.height = a.number("height", 1, MAX_IMAGE_SIZE);
    i.spp = a.number("spp", 1, MAX_SPP);
    i.sampler = a.text("sampler");
    bool known = false;
    for (uint32_t s = gpu::SAMPLER_RANDOM; s <= gpu::SAMPLER_ADAPTIVE; ++s)
        known |= i.sampler == sampler_name(s);
    if (!known) a.fail("has drt.sampler " + shown(i.sampler) + ", not one of drt's");
    i.seed = a.number("seed", 0, UINT32_MAX);
    i.max_bounces = a.number("max_bounces", 0, MAX_BOUNCES);
    i.light_samples = a.number("light_samples", 0, 64);
    i.camera = a.text("camera");
    i.camera_pose = a.text("camera_pose");
    if (!is_hex16(i.camera_pose))
        a.fail("has drt.camera_pose " + shown(i.camera_pose) + ", not 16 hex digits");
    i.adaptive = a.text("adaptive");
    if (i.adaptive.empty() != (i.sampler != "adaptive"))
        a.fail("has drt.adaptive " + shown(i.adaptive) + " for sampler " + i.sampler);

    const std::string range = a.text("sample_range");
    auto r = split(range, ':', 2);
    std::optional<uint32_t> r0, r1;
    if (r) r0 = parse_u32((*r)[0]), r1 = parse_u32((*r)[1]);
    if (!r0 || !r1 || *r0 >= *r1 || *r1 > i.spp)
        a.fail("has drt.sample_range " + shown(range) + ", not A:B with A < B <= spp " +
               std::to_string(i.spp));
    i.range = SampleRange{*r0, *r1};

    const std::string region = a.text("region");
    auto g = split(region, ',', 4);
    std::optional<uint32_t> g0, g1, g2, g3;
    if (g)
        g0 = parse_u32((*g)[0]), g1 = parse_u32((*g)[1]), g2 = parse_u32((*g)[2]),
        g3 = parse_u32((*g)[3]);
    if (!g0 || !g1 || !g2 || !g3 || *g0 >= *g2 || *g1 >= *g3 || *g2 > i.width || *g3 > i.height)
        a.fail("has drt.region " + shown(region) + ", not X0,Y0,X1,Y1 within the " +
               std::to_string(i.width) + " x " + std::to_string(i.height) + " frame");
    i.region = Region{*g0, *g1, *g2, *g3};

    i.scene = a.text("scene");
    i.version = a.text("version");
    i.device = a.text("device");
    const std::string seconds = a.text("seconds_render");
    char* end = nullptr;
    i.seconds_render = std::strtod(seconds.c_str(), &end);
    if (seconds.empty() || *end != '\0' || !std::isfinite(i.seconds_render) ||
        i.seconds_render < 0.0)
        a.fail("has drt.seconds_render " + shown(seconds) + ", not a duration");
    i.primary_rays = a.count("primary_rays");
    i.rays_total = a.count("rays_total");
    const std::string hash = a.text("film_hash");
    if (!is_hex16(hash)) a.fail("has drt.film_hash " + shown(hash) + ", not 16 hex digits");

    // The windows say the same as the attributes: the frame, and the region within it.
    const Imath::Box2i display = h.displayWindow(), data = h.dataWindow();
    if (display.min.x != 0 || display.min.y != 0 || int64_t(display.max.x) + 1 != i.width ||
        int64_t(display.max.y) + 1 != i.height)
        a.fail("has a display window that is not its " + std::to_string(i.width) + " x " +
               std::to_string(i.height) + " frame");
    if (int64_t(data.min.x) != i.region.x0 || int64_t(data.min.y) != i.region.y0 ||
        int64_t(data.max.x) + 1 != i.region.x1 || int64_t(data.max.y) + 1 != i.region.y1)
        a.fail("has a data window that is not its region " + i.region.str());
    if (i.region.pixels() > limits.max_pixels)
        a.fail("has " + std::to_string(i.region.pixels()) + " pixels, more than the " +
               std::to_string(limits.max_pixels) + " a partial may hold");

    // The channels the words come from: present, UINT, one sample per pixel.
    const Imf::ChannelList& channels = h.channels();
    auto check = [&](const char* c) {
        const Imf::Channel* ch = channels.findChannel(c);
        if (!ch) a.fail("has no channel " + std::string(c));
        if (ch->type != Imf::UINT || ch->xSampling != 1 || ch->ySampling != 1)
            a.fail("has channel " + std::string(c) + " not as 32-bit UINT, one sample a pixel");
    };
    for (const char* c : WORD_CHANNELS)
        check(c);
    check(COUNT_CHANNEL);

    if (!file.isComplete()) a.fail("is incomplete (cut short while it was written?)");
    // No compression packs more than about 1032 bytes into one (deflate's limit), so a small
    // file claiming a large region is damaged: refused before the film is allocated.
    uint64_t pixel_bytes = 0;
    for (auto c = channels.begin(); c != channels.end(); ++c)
        pixel_bytes += c.channel().type == Imf::HALF ? 2 : 4;
    if (i.region.pixels() * pixel_bytes / 1100 > bytes)
        a.fail("claims " + std::to_string(i.region.pixels()) + " pixels in " +
               std::to_string(bytes) + " bytes, more than any compression packs");
    if (!pixels) return p;
    p.film.assign(i.region.pixels(), FilmPixel{});
    Imf::FrameBuffer fb;
    insert_film_slices(fb, p.film, data);
    file.setFrameBuffer(fb);
    file.readPixels(data.min.y, data.max.y);
    if (film_hash(p.film) != hash)
        a.fail("has pixels that do not match its drt.film_hash (damaged on the way?)");

    for (const FilmPixel& px : p.film)
        if (px.count.x > i.range.size())
            a.fail("has a pixel holding " + std::to_string(px.count.x) +
                   " samples, more than its range " + i.range.str() + " has");
    return p;
}

} // namespace

std::vector<std::pair<std::string, std::string>> render_fields(const PartialInfo& i) {
    return {{"scene_hash", i.scene_hash},
            {"width", std::to_string(i.width)},
            {"height", std::to_string(i.height)},
            {"spp", std::to_string(i.spp)},
            {"sampler", i.sampler},
            {"seed", std::to_string(i.seed)},
            {"max_bounces", std::to_string(i.max_bounces)},
            {"light_samples", std::to_string(i.light_samples)},
            {"camera", i.camera},
            {"camera_pose", i.camera_pose},
            {"adaptive", i.adaptive}};
}

void write_partial(const std::string& path, const Partial& p) {
    const PartialInfo& i = p.info;
    if (i.region.x0 >= i.region.x1 || i.region.y0 >= i.region.y1 || i.region.x1 > i.width ||
        i.region.y1 > i.height || p.film.size() != i.region.pixels())
        throw Error("cannot write " + path + ": the film does not match its region " +
                    i.region.str());
    const std::string tmp = temporary_path(path);
    try {
        const Imath::Box2i display(Imath::V2i(0, 0),
                                   Imath::V2i(int(i.width) - 1, int(i.height) - 1));
        const Imath::Box2i data(Imath::V2i(int(i.region.x0), int(i.region.y0)),
                                Imath::V2i(int(i.region.x1) - 1, int(i.region.y1) - 1));
        Imf::Header header(display, data);
        auto put = [&](const char* key, const std::string& value) {
            header.insert(std::string("drt.") + key, Imf::StringAttribute(value));
        };
        put("format", FORMAT);
        for (const auto& [key, value] : render_fields(i))
            put(key.c_str(), value);
        put("sample_range", i.range.str());
        put("region", i.region.str());
        put("scene", i.scene);
        put("version", i.version);
        put("device", i.device);
        char seconds[32];
        std::snprintf(seconds, sizeof seconds, "%.6f", i.seconds_render);
        put("seconds_render", seconds);
        put("primary_rays", std::to_string(i.primary_rays));
        put("rays_total", std::to_string(i.rays_total));
        put("film_hash", film_hash(p.film));
        for (const char* c : WORD_CHANNELS)
            header.channels().insert(c, Imf::Channel(Imf::UINT));
        header.channels().insert(COUNT_CHANNEL, Imf::Channel(Imf::UINT));
        for (const char* c : MEAN_CHANNELS)
            header.channels().insert(c, Imf::Channel(Imf::FLOAT));

        std::vector<float> mean = mean_image(p.film);
        std::vector<FilmPixel> film = p.film; // Imf::Slice wants a non-const base
        Imf::FrameBuffer fb;
        insert_film_slices(fb, film, data);
        const size_t px = 4 * sizeof(float), row = px * i.region.width();
        for (int c = 0; c < 4; ++c)
            fb.insert(MEAN_CHANNELS[c], Imf::Slice::Make(Imf::FLOAT, &mean[c], data, px, row));
        Imf::OutputFile file(tmp.c_str(), header);
        file.setFrameBuffer(fb);
        file.writePixels(int(i.region.height()));
    } catch (const std::exception& e) {
        std::error_code ec;
        std::filesystem::remove(tmp, ec);
        throw Error("cannot write " + path + ": " + one_line(e.what()));
    }
    commit_temporary(tmp, path);
}

static Partial read_file(const std::string& path, const PartialLimits& limits, bool pixels) {
    std::error_code ec;
    const uint64_t bytes = std::filesystem::file_size(path, ec);
    std::ifstream in(path, std::ios::binary);
    if (ec || !in) throw Error("cannot read " + path + ": no such file, or not readable");
    try {
        Imf::StdIFStream stream(in, path.c_str());
        return read_stream(stream, bytes, path, limits, pixels);
    } catch (const Error&) {
        throw;
    } catch (const std::exception& e) {
        throw Error("cannot read " + path + ": " + one_line(e.what()));
    }
}

Partial read_partial(const std::string& path, const PartialLimits& limits) {
    return read_file(path, limits, true);
}

PartialInfo read_partial_info(const std::string& path) {
    return read_file(path, {}, false).info;
}

Partial read_partial_memory(const void* data, size_t size, const std::string& name,
                            const PartialLimits& limits) {
    try {
        MemoryStream stream(data, size, name);
        return read_stream(stream, size, name, limits);
    } catch (const Error&) {
        throw;
    } catch (const std::exception& e) {
        throw Error("cannot read " + name + ": " + one_line(e.what()));
    }
}

} // namespace drt
