#include "vsgrasp/base/shutdown.hpp"

#include <atomic>
#include <csignal>

namespace vsgrasp {
namespace {
volatile std::sig_atomic_t g_signal = 0;
std::atomic<bool> g_requested{false};

extern "C" void on_signal(int sig) {
  g_signal = sig;
  g_requested.store(true);
}
}  // namespace

void install_shutdown_handlers() {
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = 0;  // no SA_RESTART: blocking waits return early with EINTR
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}
bool shutdown_requested() { return g_requested.load(); }
void request_shutdown() { g_requested.store(true); }
int shutdown_signal() { return static_cast<int>(g_signal); }

}  // namespace vsgrasp
