// cli.h — the three commands (render, view, info) as functions, so tests can run them in
// process as well as through build/drt.
#pragma once

#include "app/options.h"

namespace drt {

int run_render(const Options& options);
int run_info(const Options& options);
// Runs a command; returns the exit code. Errors are printed as one "drt: error: ..." line.
int run_cli(int argc, char** argv);

} // namespace drt
