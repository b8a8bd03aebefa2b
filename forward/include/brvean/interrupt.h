// Stopping a long computation from outside: a process-wide hook that the
// library polls at its time steps (the Python module's Ctrl-C; the command
// line stops by its signal handlers instead). Without a hook a poll is one
// atomic load.
#pragma once

#include <stdexcept>

namespace brvean {

// Thrown out of a computation whose hook asked it to stop; what it computed
// so far is dropped. Not a RunError: the code that treats a failed forward
// run as a rejected step (calibration, identification's candidates) must let
// it through.
class Interrupted : public std::runtime_error {
 public:
  Interrupted() : std::runtime_error("interrupted") {}
};

// Returns true to stop. Called from the computing thread(s), as often as
// every time step: a hook that does real work should rate-limit itself.
using InterruptHook = bool (*)();
void SetInterruptHook(InterruptHook hook);  // nullptr: none (the default)
// Throws Interrupted if the hook says stop.
void PollInterrupt();
// Whether the hook says stop (no throw): for a thread that waits on others.
bool InterruptRequested();

}  // namespace brvean
