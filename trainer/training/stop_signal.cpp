#include "trainer/training/stop_signal.h"

#include <csignal>

namespace mg {

namespace {
volatile std::sig_atomic_t g_signal = 0;

void on_stop(int sig) {
  g_signal = sig;
  std::signal(sig, SIG_DFL);  // async-signal-safe; a second signal ends the process
}
}  // namespace

void install_stop_handlers() {
  struct sigaction sa {};
  sa.sa_handler = on_stop;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART;
  sigaction(SIGTERM, &sa, nullptr);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGUSR2, &sa, nullptr);
}

bool stop_requested() { return g_signal != 0; }

int stop_signal_number() { return int(g_signal); }

}  // namespace mg
