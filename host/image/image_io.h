// image_io.h — images out and in. EXR as docs/conventions.md fixes it: scanline, RGBA, 32-bit float,
// linear radiance, row 0 at the top. Written to a temporary name and renamed, so a failed write
// never leaves a partial file under the requested name. PNG previews are tone-mapped (exposure,
// clamp, sRGB transfer) for people.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace drt {

struct Image {
    uint32_t width = 0;
    uint32_t height = 0;
    std::vector<float> rgba; // width * height * 4, row 0 at the top
};

void write_exr(const std::string& path, const Image& image);

// A sibling temporary name for `path` (same directory, so the final rename is atomic), and
// the rename onto `path`, which removes the temporary when it fails. Every writer of drt's
// files writes the temporary, removes it on any failure, then commits.
std::string temporary_path(const std::string& path);
void commit_temporary(const std::string& tmp, const std::string& path);
Image read_exr(const std::string& path);
// Radiance RGBE (.hdr) through stb_image, linear as stored; A = 1.
Image read_hdr(const std::string& path);

// Linear radiance to 8-bit sRGB: x * 2^exposure, clamped to [0, 1], sRGB OETF, rounded.
uint8_t to_srgb8(float linear, float exposure = 0.0f);
// RGBA8 of an image after to_srgb8 (A = 255).
std::vector<uint8_t> tone_map(const Image& image, float exposure = 0.0f);
void write_png(const std::string& path, const Image& image, float exposure = 0.0f);
void write_png_rgba8(const std::string& path, uint32_t width, uint32_t height,
                     const std::vector<uint8_t>& rgba);
std::vector<uint8_t> read_png_rgba8(const std::string& path, uint32_t& width, uint32_t& height);

} // namespace drt
