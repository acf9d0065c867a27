#pragma once
// SIGINT and SIGTERM on the command line. The library keeps no global state: the front end
// installs the handlers and hands the library a stop predicate (api::DuctProgress::stop).
//  - StopOnSignal (duct): while it lives, SIGINT and SIGTERM only record that they arrived; the
//    run asks answer() before every step and stops there, writes what it has and the command
//    ends with exit_by_signal(). A signal ignored on entry (a background job's SIGINT) stays
//    ignored.
//  - DeferSignals (paper, design, --out of the document commands): the final writes must be
//    whole or absent, so SIGINT and SIGTERM are blocked while it lives; one that arrived
//    meanwhile is delivered when it ends, after the writes (the process then ends by it).
//    Before that, during the computation, the default action ends the process at once, which
//    is safe: nothing has been written yet.
//  - exit_by_signal(sig): flushes stdio, restores the default action and re-raises sig, so the
//    parent sees the process ended by the signal (a shell reports 128 + n: 130 SIGINT, 143
//    SIGTERM); _exit(128 + n) should the signal not end it.

#include <csignal>
#include <string>

namespace sphdrp::cli {

class StopOnSignal {
 public:
  StopOnSignal();
  ~StopOnSignal();
  StopOnSignal(const StopOnSignal&) = delete;
  StopOnSignal& operator=(const StopOnSignal&) = delete;

  /// The signal received since construction (SIGINT or SIGTERM), 0 if none.
  [[nodiscard]] static int received();
  /// "SIGINT", "SIGTERM", or empty: the stop predicate's answer.
  [[nodiscard]] static std::string answer();

 private:
  struct sigaction old_int_ {};
  struct sigaction old_term_ {};
};

class DeferSignals {
 public:
  DeferSignals();
  ~DeferSignals();
  DeferSignals(const DeferSignals&) = delete;
  DeferSignals& operator=(const DeferSignals&) = delete;

 private:
  sigset_t old_{};
};

/// "SIGINT" / "SIGTERM" / "signal N".
[[nodiscard]] std::string signal_name(int sig);

[[noreturn]] void exit_by_signal(int sig);

}  // namespace sphdrp::cli
