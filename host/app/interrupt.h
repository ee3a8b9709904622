// interrupt.h — SIGINT and SIGTERM during a render (README "Checkpoint and resume"): the
// handler only records the signal; the render loop asks between passes and stops there, so
// nothing is ever half-written. The exit status then says which signal it was (128 + n).
#pragma once

namespace drt {

// From here on SIGINT and SIGTERM are recorded instead of ending the process.
void catch_interrupts();
// The signal recorded (SIGINT or SIGTERM), 0 while there is none.
int interrupted();
// "SIGINT" / "SIGTERM".
const char* signal_name(int signal);

} // namespace drt
