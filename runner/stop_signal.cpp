#include "runner/stop_signal.h"

#include <csignal>
#include <initializer_list>

namespace ser {

namespace {

volatile std::sig_atomic_t gStopSignal = 0;

}  // namespace

void installStopHandlers() {
  struct sigaction sa {};
  sa.sa_handler = [](int sig) { gStopSignal = sig; };
  sigemptyset(&sa.sa_mask);
  for (int sig : {SIGTERM, SIGINT}) sigaction(sig, &sa, nullptr);
}

int stopSignal() { return gStopSignal; }

}  // namespace ser
