#pragma once
// Process-wide shutdown flag set by SIGINT / SIGTERM. The handler only
// stores to an atomic; loops poll shutdown_requested() between bounded waits.
namespace vsgrasp {

// Installs the SIGINT and SIGTERM handlers (idempotent).
void install_shutdown_handlers();
bool shutdown_requested();
// Lets code (and tests) ask for shutdown as a signal would.
void request_shutdown();
// The signal that asked for shutdown, or 0.
int shutdown_signal();

}  // namespace vsgrasp
