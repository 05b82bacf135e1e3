#pragma once
/// Graceful shutdown on SIGINT/SIGTERM. Install() must run in main() before any thread starts
/// (it blocks the signals in every thread that inherits the mask; one thread waits for them).

#include <chrono>

namespace swarmtwin {

class ShutdownSignal {
 public:
  /// Blocks SIGINT and SIGTERM and starts the thread that waits for them. Idempotent.
  static void Install();
  static bool requested();
  /// Sleeps until a signal arrives or timeout passes; true if shutdown was requested.
  static bool WaitFor(std::chrono::milliseconds timeout);
  /// Requests shutdown from inside the program (tests, a fatal error in a worker).
  static void Request();
  /// The signal that requested shutdown, or 0.
  static int signal_number();
};

}  // namespace swarmtwin
