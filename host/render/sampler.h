// sampler.h — the host's side of shaders/sampling.glsl: the stratification of an spp.
#pragma once

#include <cstdint>

namespace drt {

// Splits spp into strata_x * strata_y = spp with strata_x the largest divisor <= sqrt(spp):
// the jittered grid of a pixel (a prime spp gives 1 x spp strips).
void strata_grid(uint32_t spp, uint32_t& strata_x, uint32_t& strata_y);

} // namespace drt
