#pragma once
// Why a driver stops before its end: a signal (SIGINT, SIGTERM), or a state that is no longer
// finite. The signal handler only sets a flag (async-signal-safe); the step loops and the setup
// loops (packing generation, field builds) poll interrupt_requested(), which is one relaxed load.
#include <atomic>
#include <csignal>
#include <stdexcept>
#include <string>

namespace icefrac::scene {

namespace detail {
inline std::atomic<int>& interrupt_signal() {
  static std::atomic<int> signo{0};
  return signo;
}
inline void on_signal(int signo) { interrupt_signal().store(signo, std::memory_order_relaxed); }
} // namespace detail

/// After this, SIGINT (Ctrl-C) and SIGTERM no longer kill the program: interrupt_requested()
/// turns true, the driver stops, closes its files and writes its summary, marked interrupted.
inline void catch_interrupt() {
  std::signal(SIGINT, detail::on_signal);
  std::signal(SIGTERM, detail::on_signal);
}
inline bool interrupt_requested() noexcept { return detail::interrupt_signal().load(std::memory_order_relaxed) != 0; }
/// The shell's code for the signal that stopped the run: 128 + its number (130 SIGINT, 143
/// SIGTERM); 0 when none came.
inline int interrupt_exit_code() noexcept {
  const int s = detail::interrupt_signal().load(std::memory_order_relaxed);
  return s ? 128 + s : 0;
}

/// Thrown from a setup loop (packing generation, a scene build) when a signal came: there is no
/// step yet to stop after.
class Interrupted : public std::runtime_error {
public:
  explicit Interrupted(const std::string& during) : std::runtime_error("interrupted during " + during) {}
};
/// Throws Interrupted when a signal came; `during` names the setup stage.
inline void throw_if_interrupted(const char* during) {
  if (interrupt_requested()) throw Interrupted(during);
}

/// A position, velocity or force that is NaN or infinite: the run stops at once (exit 1).
class NonFiniteState : public std::runtime_error {
public:
  using std::runtime_error::runtime_error;
};

} // namespace icefrac::scene
