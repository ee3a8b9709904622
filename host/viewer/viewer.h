// viewer.h — `drt view`: a GLFW window that shows the progressive accumulation.
#pragma once

#include "app/options.h"

namespace drt {

int run_view(const Options& options);

} // namespace drt
