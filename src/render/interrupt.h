#pragma once
// Ctrl-C and SIGTERM during long work: the handler only records the signal;
// the render loop polls it between tiles and stops within a fraction of a second,
// so the command can remove its temporary file and exit 128 + signal.
namespace deflect {

// Installs handlers for SIGINT and SIGTERM (idempotent).
void install_interrupt_handlers();
// The signal received since installation, or 0.
int interrupt_signal();
bool interrupted();

}  // namespace deflect
