// Cooperative interruption: long kernels call poll_interrupt() between chunks of work. The
// binding layer installs a checker that looks at Python's pending signals (Ctrl-C, SIGTERM with a
// handler); when one is pending, the kernel unwinds with Interrupted and the Python exception
// (KeyboardInterrupt, SystemExit, ...) that the handler raised reaches the caller.
#pragma once

#include <atomic>
#include <cstdint>
#include <stdexcept>

namespace crustmesh {

struct Interrupted : std::runtime_error {
  Interrupted() : std::runtime_error("interrupted") {}
};

using InterruptChecker = bool (*)();

// The checker, set once by the binding layer; null means "never interrupted" (plain C++ use).
inline std::atomic<InterruptChecker>& interrupt_checker() {
  static std::atomic<InterruptChecker> checker{nullptr};
  return checker;
}

// Throws Interrupted when the checker reports a pending interruption. Call it only from the
// thread that entered the kernel, every few hundred thousand elementary steps.
inline void poll_interrupt() {
  const InterruptChecker check = interrupt_checker().load(std::memory_order_relaxed);
  if (check != nullptr && check()) throw Interrupted();
}

// Calls poll_interrupt() once every `period` calls of tick().
class InterruptPoller {
 public:
  explicit InterruptPoller(std::uint32_t period = 1u << 16) : period_(period) {}
  void tick() {
    if (++count_ >= period_) {
      count_ = 0;
      poll_interrupt();
    }
  }

 private:
  std::uint32_t period_;
  std::uint32_t count_ = 0;
};

}  // namespace crustmesh
