// A user's request to stop a long solve (Ctrl-C in the Python module).
//
// A host that can be interrupted calls request_interrupt() (it is safe from a
// signal handler or another thread); long loops ask interrupt_requested() at
// their natural steps (a lumped cycle, a sweep point, an extraction stage) and
// throw Interrupted saying where they were. The question costs one atomic load,
// so it may be asked every cycle.
#pragma once

#include <atomic>
#include <stdexcept>
#include <string>

namespace microcomp {

/// A solve stopped on the user's request; what() says where it had got to.
class Interrupted : public std::runtime_error {
 public:
  explicit Interrupted(const std::string& where) : std::runtime_error("interrupted: " + where) {}
};

namespace detail {
inline std::atomic<bool>& interrupt_flag() {
  static std::atomic<bool> flag{false};
  return flag;
}
}  // namespace detail

/// Asks every running solve to stop at its next step.
inline void request_interrupt() { detail::interrupt_flag().store(true); }
/// Withdraws the request (before the next solve starts).
inline void clear_interrupt() { detail::interrupt_flag().store(false); }
/// Whether a long loop should stop now (then it throws Interrupted).
inline bool interrupt_requested() {
  return detail::interrupt_flag().load(std::memory_order_relaxed);
}

}  // namespace microcomp
