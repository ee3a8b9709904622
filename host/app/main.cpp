// main.cpp — drt: a distribution ray tracer on Vulkan compute. `drt render | view | info`;
// see options.h for the command line and cli.cpp for what each command does.
#include "app/cli.h"

int main(int argc, char** argv) {
    return drt::run_cli(argc, argv);
}
