#pragma once
// Ctrl-C during a long command: the first SIGINT (or SIGTERM) asks it to stop early and
// finish with what it has (an `orslam run` of an hour's recording keeps its trajectories,
// clouds and metrics up to there); the second ends the process at once, as without this.

namespace orslam {

// From here on, the first SIGINT or SIGTERM prints `message` on stderr and turns
// stop_requested() true, and restores the signals' default action for the next one.
// A signal the process ignores (a background job's SIGINT) stays ignored.
void stop_early_on_interrupt(const char* message);

// True once such a signal came (async-signal-safe: an atomic flag).
bool stop_requested();

}  // namespace orslam
