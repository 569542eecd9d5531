#include "core/stop_request.h"

#include <csignal>

#include <gtest/gtest.h>

namespace orslam {
namespace {

// In a child process (a death test): the first Ctrl-C only raises the flag, with the
// message; the second ends the process as Ctrl-C does by default.
TEST(StopRequest, FirstInterruptAsksSecondEnds) {
  EXPECT_EXIT(
      {
        stop_early_on_interrupt("stopping early\n");
        if (stop_requested()) std::_Exit(3);
        std::raise(SIGINT);
        if (!stop_requested()) std::_Exit(4);
        std::raise(SIGINT);
        std::_Exit(5);  // not reached
      },
      testing::KilledBySignal(SIGINT), "stopping early");
}

}  // namespace
}  // namespace orslam
