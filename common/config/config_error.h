#pragma once
// The error every configuration check throws: it names the offending field so that the user
// can find it (e.g. "scene.num_agents: 60 exceeds the spawn capacity 48 of roundabout").
#include <stdexcept>
#include <string>

namespace copo {

class ConfigError : public std::invalid_argument {
 public:
  ConfigError(const std::string& field, const std::string& message)
      : std::invalid_argument(field + ": " + message), field_(field) {}
  const std::string& field() const { return field_; }

 private:
  std::string field_;
};

}  // namespace copo
