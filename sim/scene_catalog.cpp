#include "sim/scene_catalog.h"

#include <mutex>

#include "common/config_error.h"

namespace copo::sim {

const std::vector<std::string>& scene_names() {
  static const std::vector<std::string> kNames = {"roundabout", "intersection"};
  return kNames;
}

SceneSpec scene_spec(const std::string& name) {
  // Networks are immutable, so one shared copy per kind serves every scene instance.
  static std::mutex mu;
  static std::shared_ptr<const RoadNetwork> roundabout, intersection;
  std::lock_guard<std::mutex> lock(mu);
  if (name == "roundabout") {
    if (!roundabout) roundabout = build_roundabout();
    return {name, 40, 40.0, roundabout};
  }
  if (name == "intersection") {
    if (!intersection) intersection = build_intersection();
    return {name, 30, 40.0, intersection};
  }
  std::string known;
  for (const auto& n : scene_names()) known += (known.empty() ? "" : ", ") + n;
  throw ConfigError("scene", "unknown scene name '" + name + "' (known: " + known + ")");
}

}  // namespace copo::sim
