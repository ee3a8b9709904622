// image_io.cpp — OpenEXR (Imf::OutputFile with FLOAT channels) and PNG through stb.
#include "image/image_io.h"

#include "error.h"

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>
#include <ImfOutputFile.h>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <cerrno>
#include <filesystem>
#include <stb_image.h>
#include <stb_image_write.h>
#include <unistd.h>

namespace drt {

std::string temporary_path(const std::string& path) {
    return path + ".tmp" + std::to_string(::getpid());
}

void commit_temporary(const std::string& tmp, const std::string& path) {
    std::error_code ec;
    std::filesystem::rename(tmp, path, ec);
    if (ec) {
        const std::string why = ec.message(); // before remove() overwrites ec
        std::filesystem::remove(tmp, ec);
        throw Error("cannot write " + path + ": " + why);
    }
}

void write_exr(const std::string& path, const Image& image) {
    if (image.width == 0 || image.height == 0) throw Error("cannot write an empty image");
    std::string tmp = temporary_path(path);
    try {
        Imf::Header header(static_cast<int>(image.width), static_cast<int>(image.height));
        const char* names[4] = {"R", "G", "B", "A"};
        for (const char* n : names) header.channels().insert(n, Imf::Channel(Imf::FLOAT));
        Imf::OutputFile file(tmp.c_str(), header);
        Imf::FrameBuffer fb;
        char* base = reinterpret_cast<char*>(const_cast<float*>(image.rgba.data()));
        const size_t px = 4 * sizeof(float);
        for (int c = 0; c < 4; ++c)
            fb.insert(names[c], Imf::Slice(Imf::FLOAT, base + c * sizeof(float), px,
                                           px * image.width));
        file.setFrameBuffer(fb);
        file.writePixels(static_cast<int>(image.height));
    } catch (const std::exception& e) {
        std::error_code ec;
        std::filesystem::remove(tmp, ec);
        throw Error("cannot write " + path + ": " + e.what());
    }
    commit_temporary(tmp, path);
}

Image read_exr(const std::string& path) {
    try {
        Imf::InputFile file(path.c_str());
        Imath::Box2i dw = file.header().dataWindow();
        Image image;
        image.width = static_cast<uint32_t>(dw.max.x - dw.min.x + 1);
        image.height = static_cast<uint32_t>(dw.max.y - dw.min.y + 1);
        image.rgba.assign(size_t(image.width) * image.height * 4, 1.0f);
        Imf::FrameBuffer fb;
        const char* names[4] = {"R", "G", "B", "A"};
        const size_t px = 4 * sizeof(float);
        char* base = reinterpret_cast<char*>(image.rgba.data()) -
                     (size_t(dw.min.x) + size_t(dw.min.y) * image.width) * px;
        for (int c = 0; c < 4; ++c)
            fb.insert(names[c], Imf::Slice(Imf::FLOAT, base + c * sizeof(float), px,
                                           px * image.width, 1, 1, c == 3 ? 1.0 : 0.0));
        file.setFrameBuffer(fb);
        file.readPixels(dw.min.y, dw.max.y);
        return image;
    } catch (const std::exception& e) {
        throw Error("cannot read " + path + ": " + e.what());
    }
}

Image read_hdr(const std::string& path) {
    int w = 0, h = 0, n = 0;
    FILE* f = std::fopen(path.c_str(), "rb");
    if (!f) throw Error("cannot read " + path + ": " + std::strerror(errno));
    const bool hdr = stbi_is_hdr_from_file(f);
    std::fclose(f);
    if (!hdr) throw Error("cannot read " + path + ": not a Radiance .hdr file");
    float* data = stbi_loadf(path.c_str(), &w, &h, &n, 4);
    if (!data) throw Error("cannot read " + path + ": " + stbi_failure_reason());
    Image image{static_cast<uint32_t>(w), static_cast<uint32_t>(h),
                std::vector<float>(data, data + size_t(w) * h * 4)};
    stbi_image_free(data);
    return image;
}

uint8_t to_srgb8(float linear, float exposure) {
    float x = linear * std::exp2(exposure);
    if (!(x > 0.0f)) x = 0.0f; // NaN and negatives to black
    x = std::min(x, 1.0f);
    float s = x <= 0.0031308f ? 12.92f * x : 1.055f * std::pow(x, 1.0f / 2.4f) - 0.055f;
    return static_cast<uint8_t>(std::lround(s * 255.0f));
}

std::vector<uint8_t> tone_map(const Image& image, float exposure) {
    std::vector<uint8_t> out(size_t(image.width) * image.height * 4);
    for (size_t i = 0; i < size_t(image.width) * image.height; ++i) {
        for (int c = 0; c < 3; ++c) out[4 * i + c] = to_srgb8(image.rgba[4 * i + c], exposure);
        out[4 * i + 3] = 255;
    }
    return out;
}

void write_png_rgba8(const std::string& path, uint32_t width, uint32_t height,
                     const std::vector<uint8_t>& rgba) {
    std::string tmp = temporary_path(path);
    if (!stbi_write_png(tmp.c_str(), static_cast<int>(width), static_cast<int>(height), 4,
                        rgba.data(), static_cast<int>(width * 4))) {
        std::error_code ec;
        std::filesystem::remove(tmp, ec);
        throw Error("cannot write " + path);
    }
    commit_temporary(tmp, path);
}

void write_png(const std::string& path, const Image& image, float exposure) {
    write_png_rgba8(path, image.width, image.height, tone_map(image, exposure));
}

std::vector<uint8_t> read_png_rgba8(const std::string& path, uint32_t& width, uint32_t& height) {
    int w, h, n;
    unsigned char* data = stbi_load(path.c_str(), &w, &h, &n, 4);
    if (!data) throw Error("cannot read " + path);
    std::vector<uint8_t> out(data, data + size_t(w) * h * 4);
    stbi_image_free(data);
    width = static_cast<uint32_t>(w);
    height = static_cast<uint32_t>(h);
    return out;
}

} // namespace drt
