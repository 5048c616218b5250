// SIGINT and SIGTERM handled for the lifetime of a scope (the clean stop of `run`, the forwarding
// of `flutter`), the previous handlers put back at its end.
#pragma once
#include <csignal>

namespace sg::driver {

class SignalScope {
 public:
  // `flags`: SA_RESETHAND (a second signal acts as usual) or 0 (no SA_RESTART either, so a
  // blocking poll() returns at once).
  SignalScope(void (*handler)(int), int flags) {
    Action sa{};
    sa.sa_handler = handler;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = flags;
    sigaction(SIGINT, &sa, &old_int_);
    sigaction(SIGTERM, &sa, &old_term_);
  }
  ~SignalScope() {
    sigaction(SIGINT, &old_int_, nullptr);
    sigaction(SIGTERM, &old_term_, nullptr);
  }
  SignalScope(const SignalScope&) = delete;
  SignalScope& operator=(const SignalScope&) = delete;

 private:
  using Action = struct sigaction;
  Action old_int_{}, old_term_{};
};

}  // namespace sg::driver
