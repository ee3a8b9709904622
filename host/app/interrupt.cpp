// interrupt.cpp — the handler stores the signal in a sig_atomic_t and returns (the only thing
// a handler may safely do); everything else happens in the render loop.
#include "app/interrupt.h"

#include <csignal>

namespace drt {

namespace {
volatile std::sig_atomic_t caught = 0;
extern "C" void on_signal(int s) {
    caught = s;
}
} // namespace

void catch_interrupts() {
    struct sigaction a {};
    a.sa_handler = on_signal;
    sigemptyset(&a.sa_mask);
    a.sa_flags = SA_RESTART; // system calls in progress carry on; the loop checks the flag
    sigaction(SIGINT, &a, nullptr);
    sigaction(SIGTERM, &a, nullptr);
}

int interrupted() {
    return caught;
}

const char* signal_name(int s) {
    return s == SIGINT ? "SIGINT" : s == SIGTERM ? "SIGTERM" : "a signal";
}

} // namespace drt
