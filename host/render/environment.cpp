// environment.cpp — the sampling tables of the equirectangular environment map that
// shaders/environment.glsl reads. The map is a piecewise-constant function over the unit
// square (nearest lookups: each pixel is constant over its rectangle), sampled in proportion
// to f(i, j) = luminance x sin(theta_j), theta_j at the row's centre: the sin is the Jacobian
// of the equirectangular mapping (d omega = 2 pi^2 sin(theta) du dv), so rows near the poles,
// which cover little solid angle, get few samples (pbrt-v3 14.2.4). A marginal cdf picks the
// row, the row's conditional cdf the column (pbrt-v3 13.6.7, "2D Sampling with Multidimensional
// Transformations"). Sums are in double and divided by their total, so a row or pixel of
// zero weight has a zero-width interval exactly and is never picked.
#include "render/environment.h"

#include <cmath>

namespace drt {

static double luminance(const glm::vec3& c) {
    return 0.2126 * c.x + 0.7152 * c.y + 0.0722 * c.z;
}

void pack_environment(const EnvironmentMap& map, FlatScene& flat) {
    const uint32_t w = map.width, h = map.height;
    if (w == 0 || h == 0) return;
    std::vector<double> f(size_t(w) * h);
    std::vector<double> row(h, 0.0);
    double total = 0.0;
    for (uint32_t j = 0; j < h; ++j) {
        const double sin_theta = std::sin(M_PI * (j + 0.5) / h);
        for (uint32_t i = 0; i < w; ++i) {
            double v = std::max(0.0, luminance(map.radiance[size_t(j) * w + i])) * sin_theta;
            f[size_t(j) * w + i] = v;
            row[j] += v;
        }
        total += row[j];
    }
    if (!(total > 0.0)) return; // black everywhere: no light, a black background
    flat.env_width = w;
    flat.env_height = h;
    flat.env_texels.resize(size_t(w) * h);
    // The pdf over [0,1]^2 of a pixel: its share of the total over its area 1 / (w h).
    const double pixels = double(w) * h;
    for (size_t k = 0; k < f.size(); ++k)
        flat.env_texels[k] = glm::vec4(map.radiance[k], float(f[k] * pixels / total));
    // [0, h]: the marginal cdf over rows; then row j's conditional cdf, w + 1 entries from
    // (h + 1) + j (w + 1).
    flat.env_cdf.assign(size_t(h + 1) + size_t(h) * (w + 1), 0.0f);
    double sum = 0.0;
    for (uint32_t j = 0; j < h; ++j) {
        sum += row[j];
        flat.env_cdf[j + 1] = float(sum / total);
        float* c = &flat.env_cdf[size_t(h + 1) + size_t(j) * (w + 1)];
        double s = 0.0;
        for (uint32_t i = 0; i < w; ++i) {
            s += f[size_t(j) * w + i];
            // A row of zero weight is never picked; any cdf does for it.
            c[i + 1] = row[j] > 0.0 ? float(s / row[j]) : float(double(i + 1) / w);
        }
        c[w] = 1.0f;
    }
    flat.env_cdf[h] = 1.0f;
}

} // namespace drt
