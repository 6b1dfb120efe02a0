#pragma once
// SIGINT / SIGTERM set a process-wide flag, so that long-running loops finish the current step
// and shut down cleanly (final checkpoint, DDS participants deleted).
#include <atomic>
#include <csignal>

namespace copo {

inline std::atomic<bool>& stop_flag() {
  static std::atomic<bool> flag{false};
  return flag;
}
inline void install_stop_handlers() {
  auto handler = [](int) { stop_flag() = true; };
  std::signal(SIGINT, handler);
  std::signal(SIGTERM, handler);
}
inline bool stop_requested() { return stop_flag().load(); }

}  // namespace copo
