// error.h — drt::Error, every user-facing failure: one clear line on stderr, printed by the
// command line front end (app/cli.cpp), and a non-zero exit. Anything that can fail on bad
// input, from option parsing to the Vulkan device, throws it.
#pragma once

#include <stdexcept>

namespace drt {

struct Error : std::runtime_error {
    using std::runtime_error::runtime_error;
};

} // namespace drt
