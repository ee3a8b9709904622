// sampler.cpp — the jittered sampler's grid (Shirley 10.11.1): as square as the sample count
// allows; the sobol sampler's epoch columns.
#include "render/sampler.h"

#include "render/sobol_epochs.h"

#include <algorithm>
#include <bit>
#include <cmath>

namespace drt {

void strata_grid(uint32_t spp, uint32_t& strata_x, uint32_t& strata_y) {
    uint32_t x = static_cast<uint32_t>(std::sqrt(static_cast<double>(spp)));
    while (x > 1 && spp % x != 0) --x;
    strata_x = std::max(1u, x);
    strata_y = std::max(1u, spp / strata_x);
}

void pack_sobol_epochs(uint32_t spp, gpu::SceneGlobals& globals) {
    for (auto& c : globals.sobol_epoch_columns) c = glm::uvec4(0);
    if (spp == 0 || (spp & (spp - 1)) != 0 || spp > (1u << gpu::SOBOL_EPOCH_LOG2_MAX)) return;
    const uint32_t m = static_cast<uint32_t>(std::countr_zero(spp));
    for (uint32_t k = 0; m + k < 32; ++k) globals.sobol_epoch_columns[k / 4][k % 4] =
        SOBOL_EPOCH_COLUMNS[m][k];
}

} // namespace drt
