// sampler.cpp — the jittered sampler's grid (Shirley 10.11.1): as square as the sample count
// allows.
#include "render/sampler.h"

#include <algorithm>
#include <cmath>

namespace drt {

void strata_grid(uint32_t spp, uint32_t& strata_x, uint32_t& strata_y) {
    uint32_t x = static_cast<uint32_t>(std::sqrt(static_cast<double>(spp)));
    while (x > 1 && spp % x != 0) --x;
    strata_x = std::max(1u, x);
    strata_y = std::max(1u, spp / strata_x);
}

} // namespace drt
