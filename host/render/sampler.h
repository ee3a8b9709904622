// sampler.h — the host's side of shaders/sampling.glsl: the stratification of an spp and the
// `sobol` sampler's epoch columns.
#pragma once

#include "layout.h"

#include <cstdint>

namespace drt {

// Splits spp into strata_x * strata_y = spp with strata_x the largest divisor <= sqrt(spp):
// the jittered grid of a pixel (a prime spp gives 1 x spp strips).
void strata_grid(uint32_t spp, uint32_t& strata_x, uint32_t& strata_y);

// Fills globals.sobol_epoch_columns for an epoch of spp samples: the columns of
// host/render/sobol_epochs.h for a power of two up to 2^SOBOL_EPOCH_LOG2_MAX, zeros otherwise
// (sobol_2d then takes Sobol's own sequence).
void pack_sobol_epochs(uint32_t spp, gpu::SceneGlobals& globals);

} // namespace drt
