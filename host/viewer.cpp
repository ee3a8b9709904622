// viewer.cpp — `drt view` (not yet written).
#include "viewer.h"

#include "scene/scene.h"

namespace drt {

int run_view(const Options&) { throw Error("drt view is not implemented yet; use drt render"); }

} // namespace drt
