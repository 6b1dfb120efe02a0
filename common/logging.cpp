#include "common/logging.h"

#include <cstdlib>
#include <stdexcept>

namespace copo {

spdlog::level::level_enum parse_log_level(const std::string& name, const std::string& source) {
  static const char* kNames[] = {"trace", "debug", "info", "warn", "error", "critical", "off"};
  for (int i = 0; i < 7; ++i) {
    if (name == kNames[i]) return static_cast<spdlog::level::level_enum>(i);
  }
  if (name == "warning") return spdlog::level::warn;
  throw std::invalid_argument(source + ": unknown log level '" + name +
                              "' (expected trace, debug, info, warn, error, critical or off)");
}

void init_logging(const std::string& cli_level) {
  spdlog::level::level_enum level = spdlog::level::info;
  if (!cli_level.empty()) {
    level = parse_log_level(cli_level, "--log-level");
  } else if (const char* env = std::getenv("COPO_LOG_LEVEL"); env != nullptr && *env != '\0') {
    level = parse_log_level(env, "COPO_LOG_LEVEL");
  }
  spdlog::set_level(level);
  spdlog::set_pattern("[%H:%M:%S.%e] [%^%l%$] %v");
}

}  // namespace copo
