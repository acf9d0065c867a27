#include "signals.hpp"

#include <fmt/format.h>
#include <pthread.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>

namespace sphdrp::cli {

namespace {

volatile std::sig_atomic_t g_received = 0;

extern "C" void record_signal(int sig) { g_received = sig; }

void install(int sig, struct sigaction& old) {
  struct sigaction current {};
  ::sigaction(sig, nullptr, &current);
  old = current;
  if (current.sa_handler == SIG_IGN) return;  // ignored on entry: stays ignored
  struct sigaction sa {};
  sa.sa_handler = record_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART;
  ::sigaction(sig, &sa, nullptr);
}

}  // namespace

StopOnSignal::StopOnSignal() {
  g_received = 0;
  install(SIGINT, old_int_);
  install(SIGTERM, old_term_);
}

StopOnSignal::~StopOnSignal() {
  ::sigaction(SIGINT, &old_int_, nullptr);
  ::sigaction(SIGTERM, &old_term_, nullptr);
}

int StopOnSignal::received() { return static_cast<int>(g_received); }

std::string StopOnSignal::answer() {
  const int sig = received();
  return sig == 0 ? std::string() : signal_name(sig);
}

DeferSignals::DeferSignals() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  ::pthread_sigmask(SIG_BLOCK, &set, &old_);
}

DeferSignals::~DeferSignals() { ::pthread_sigmask(SIG_SETMASK, &old_, nullptr); }

std::string signal_name(int sig) {
  if (sig == SIGINT) return "SIGINT";
  if (sig == SIGTERM) return "SIGTERM";
  return fmt::format("signal {}", sig);
}

void exit_by_signal(int sig) {
  std::fflush(nullptr);
  struct sigaction sa {};
  sa.sa_handler = SIG_DFL;
  sigemptyset(&sa.sa_mask);
  ::sigaction(sig, &sa, nullptr);
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, sig);
  ::pthread_sigmask(SIG_UNBLOCK, &set, nullptr);
  std::raise(sig);
  ::_exit(128 + sig);
}

}  // namespace sphdrp::cli
