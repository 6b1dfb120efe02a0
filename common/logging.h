#pragma once
// Process-wide logging on spdlog. The level comes from the command line when given, else from
// the COPO_LOG_LEVEL environment variable, else "info".
#include <spdlog/spdlog.h>

#include <string>

namespace copo {

// Parses a level name (trace, debug, info, warn, error, critical, off). Throws
// std::invalid_argument naming `source` (e.g. "--log-level" or "COPO_LOG_LEVEL") when unknown.
spdlog::level::level_enum parse_log_level(const std::string& name, const std::string& source);

// Sets the default logger's level and pattern. `cli_level` empty means "not given".
void init_logging(const std::string& cli_level = "");

}  // namespace copo
