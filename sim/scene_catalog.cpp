#include "sim/scene_catalog.h"

#include <algorithm>
#include <map>
#include <mutex>
#include <stdexcept>

#include "common/config/config_error.h"
#include "sim/scene_config.h"

namespace copo::sim {
namespace {

struct Built {
  std::shared_ptr<const RoadNetwork> network;
  std::vector<StaticBox> static_boxes;
};

struct Registry {
  std::mutex mu;
  std::map<std::string, SceneSpec> specs;
  std::map<std::pair<std::string, int>, Built> built;  // by scene and version, on first use
};

// Constructed on first use, so that registrations from any translation unit's static
// initialisers find it.
Registry& registry() {
  static Registry r;
  return r;
}

}  // namespace

SceneRegistration::SceneRegistration(SceneSpec spec) {
  if (spec.name.empty() || !spec.build_network)
    throw std::logic_error("scene registration without a name or a network builder");
  if (spec.observation.dim(72) != spec.observation_size)
    throw std::logic_error("scene " + spec.name + ": its observation layout gives " +
                           std::to_string(spec.observation.dim(72)) +
                           " values at 72 lidar rays, not the registered " +
                           std::to_string(spec.observation_size));
  Registry& r = registry();
  std::lock_guard<std::mutex> lock(r.mu);
  const std::string name = spec.name;
  if (!r.specs.emplace(name, std::move(spec)).second)
    throw std::logic_error("scene " + name + " registered twice");
}

std::vector<std::string> scene_names() {
  Registry& r = registry();
  std::lock_guard<std::mutex> lock(r.mu);
  std::vector<const SceneSpec*> specs;
  for (const auto& [name, spec] : r.specs) specs.push_back(&spec);
  std::stable_sort(specs.begin(), specs.end(),
                   [](const SceneSpec* a, const SceneSpec* b) { return a->order < b->order; });
  std::vector<std::string> names;
  for (const SceneSpec* s : specs) names.push_back(s->name);
  return names;
}

SceneSpec scene_spec(const std::string& name) { return scene_spec(name, kLatestRoadNetwork); }

SceneSpec scene_spec(const std::string& name, int version) {
  if (version < 1 || version > kLatestRoadNetwork)
    throw ConfigError("scene.road_network_version", "must be in [1, " +
                                                        std::to_string(kLatestRoadNetwork) +
                                                        "] (got " + std::to_string(version) + ")");
  Registry& r = registry();
  {
    std::lock_guard<std::mutex> lock(r.mu);
    const auto it = r.specs.find(name);
    if (it != r.specs.end()) {
      // Networks are immutable, so one shared copy per kind and version serves every scene.
      SceneSpec spec = it->second;
      Built& b = r.built[{name, version}];
      if (!b.network) {
        b.network = spec.build_network(version);
        if (spec.build_static_boxes) b.static_boxes = spec.build_static_boxes(*b.network);
      }
      spec.network = b.network;
      spec.static_boxes = b.static_boxes;
      return spec;
    }
  }
  std::string known;
  for (const auto& n : scene_names()) known += (known.empty() ? "" : ", ") + n;
  throw ConfigError("scene", "unknown scene name '" + name + "' (known: " + known + ")");
}

}  // namespace copo::sim
