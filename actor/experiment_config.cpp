#include "actor/experiment_config.h"

#include <google/protobuf/io/tokenizer.h>
#include <google/protobuf/text_format.h>

#include <fstream>
#include <functional>
#include <map>
#include <sstream>

#include "common/config/config_error.h"
#include "common/config/proto_fields.h"
#include "sim/scene_section.h"

// The experiment fields that map one to one onto TrainConfig members of the same name.
// clang-format off
#define COPO_EXPERIMENT_FIELDS(X) \
  X(seed) \
  X(max_env_steps) \
  X(env_steps_per_batch) \
  X(num_envs) \
  X(fragment_length) \
  X(sgd_epochs) \
  X(minibatch) \
  X(lr) \
  X(clip) \
  X(vf_clip) \
  X(kl_coef) \
  X(kl_target) \
  X(gamma_individual) \
  X(gamma_neighbourhood) \
  X(gamma_global) \
  X(lambda) \
  X(neighbourhood_radius) \
  X(hidden) \
  X(lcf_lr) \
  X(lcf_epochs) \
  X(lcf_init_degrees) \
  X(lcf_init_std) \
  X(lcf_gradient) \
  X(matmul) \
  X(precision) \
  X(update_threads) \
  X(neighbourhood) \
  X(mean_field_radius) \
  X(concat_radius) \
  X(concat_neighbours)
// clang-format on

namespace copo::learner {
namespace {

class CollectErrors : public google::protobuf::io::ErrorCollector {
 public:
  void AddError(int line, google::protobuf::io::ColumnNumber column,
                const std::string& message) override {
    if (!seen) {
      seen = true;
      first_line = line + 1;  // 0 when the parser gives no line (e.g. missing required fields)
      first_column = column + 1;
      first_message = message;
    }
  }
  bool seen = false;
  int first_line = 0, first_column = 0;
  std::string first_message;
};

// Line (1-based) of a field in the parsed text, or 0 when it was not written there.
int line_of(const google::protobuf::TextFormat::ParseInfoTree& tree,
            const google::protobuf::Message& msg, const std::string& dotted) {
  const auto* desc = msg.GetDescriptor();
  const auto dot = dotted.find('.');
  if (dot != std::string::npos) {
    const auto* field = desc->FindFieldByName(dotted.substr(0, dot));
    if (!field || field->type() != google::protobuf::FieldDescriptor::TYPE_MESSAGE) return 0;
    const auto* sub = tree.GetTreeForNested(field, -1);
    const auto* sub_msg = &msg.GetReflection()->GetMessage(msg, field);
    return sub ? line_of(*sub, *sub_msg, dotted.substr(dot + 1)) : 0;
  }
  const auto* field = desc->FindFieldByName(dotted);
  if (!field) return 0;
  const auto loc = tree.GetLocation(field, -1);
  return loc.line >= 0 ? loc.line + 1 : 0;
}

}  // namespace

TrainConfig preset(const std::string& name) {
  TrainConfig c;
  if (name == "paper" || name.empty()) return c;
  if (name == "authors-code") {
    c.kl_coef = 0.2;
    c.neighbourhood_radius = 40.0;
    c.env_steps_per_batch = 1600;
    c.scene.delay_done = 25;  // MetaDrive 0.2.5 keeps crashed cars 25 steps
    return c;
  }
  throw ConfigError("preset", "unknown preset '" + name + "' (known: paper, authors-code)");
}

TrainConfig from_proto(const proto::Experiment& e) {
  TrainConfig c = preset(e.has_preset() ? e.preset() : "paper");
  sim::apply_section(e.scene(), c.scene);
  c.algorithm = parse_algorithm(e.algorithm());
#define COPO_FROM(name) \
  if (e.has_##name()) c.name = e.name();
  COPO_EXPERIMENT_FIELDS(COPO_FROM)
#undef COPO_FROM
  c.scene = sim::resolve_scene_config(c.scene);
  validate(c);
  return c;
}

TrainConfig from_saved_proto(const proto::Experiment& saved) {
  proto::Experiment e = saved;
  if (!e.has_lcf_gradient()) e.set_lcf_gradient("product_of_means");
  if (!e.has_neighbourhood()) e.set_neighbourhood("acted");
  if (!e.scene().has_respawn_rule()) e.mutable_scene()->set_respawn_rule("fill_in_order");
  // Trained before the scenes followed MetaDrive 0.2.5 in these (tests/fidelity).
  proto::SceneSection& scene = *e.mutable_scene();
  if (!scene.has_spawn_at_rest()) scene.set_spawn_at_rest(true);
  if (!scene.has_lidar_sees_every_height()) scene.set_lidar_sees_every_height(true);
  if (!scene.has_detectors_start_ahead()) scene.set_detectors_start_ahead(true);
  if (!scene.has_spawn_slots_from_road_start()) scene.set_spawn_slots_from_road_start(true);
  if (!scene.has_uniform_vehicles()) scene.set_uniform_vehicles(true);
  if (!scene.has_line_contact_at_centre()) scene.set_line_contact_at_centre(true);
  if (!scene.has_road_network_version()) scene.set_road_network_version(1);
  if (!scene.has_yaw_rate_from_body()) scene.set_yaw_rate_from_body(true);
  if (!scene.has_next_checkpoint_at_road_centre()) scene.set_next_checkpoint_at_road_centre(true);
  if (!e.has_num_envs()) e.set_num_envs(1);
  if (!e.has_update_threads()) e.set_update_threads(1);
  if (!e.has_fragment_length()) e.set_fragment_length(0);
  return from_proto(e);
}

std::string training_difference(const TrainConfig& saved, const TrainConfig& resumed) {
  proto::Experiment a = to_proto(saved), b = to_proto(resumed);
  for (auto* e : {&a, &b}) {
    e->clear_max_env_steps();
    e->clear_matmul();
    e->clear_precision();
    e->clear_update_threads();  // the same update, rounded differently
  }
  // Field by field (the scene section's fields prefixed "scene."), in declaration order.
  std::function<std::string(const google::protobuf::Message&, const google::protobuf::Message&,
                            const std::string&)>
      diff = [&](const google::protobuf::Message& x, const google::protobuf::Message& y,
                 const std::string& prefix) -> std::string {
    const auto* d = x.GetDescriptor();
    const auto* rx = x.GetReflection();
    const auto* ry = y.GetReflection();
    for (int i = 0; i < d->field_count(); ++i) {
      const auto* f = d->field(i);
      if (f->is_repeated()) continue;
      if (f->type() == google::protobuf::FieldDescriptor::TYPE_MESSAGE) {
        const std::string inner =
            diff(rx->GetMessage(x, f), ry->GetMessage(y, f), prefix + f->name() + ".");
        if (!inner.empty()) return inner;
        continue;
      }
      std::string vx, vy;
      if (rx->HasField(x, f)) google::protobuf::TextFormat::PrintFieldValueToString(x, f, -1, &vx);
      if (ry->HasField(y, f)) google::protobuf::TextFormat::PrintFieldValueToString(y, f, -1, &vy);
      if (vx != vy)
        return prefix + f->name() + ": " + (vx.empty() ? "unset" : vx) + " in the checkpoint, " +
               (vy.empty() ? "unset" : vy) + " here";
    }
    return "";
  };
  return diff(a, b, "");
}

proto::Experiment to_proto(const TrainConfig& c) {
  proto::Experiment e;
  *e.mutable_scene() = sim::to_section(c.scene);
  e.set_algorithm(algorithm_name(c.algorithm));
#define COPO_TO(name) e.set_##name(c.name);
  COPO_EXPERIMENT_FIELDS(COPO_TO)
#undef COPO_TO
  return e;
}

std::string set_experiment_field(proto::Experiment& e, const std::string& key_value) {
  const auto eq = key_value.find('=');
  if (eq != std::string::npos && key_value.compare(0, eq, "scene") == 0)
    return set_field(e, "scene.name" + key_value.substr(eq), {});
  return set_field(e, key_value, {"scene."});
}

TrainConfig parse_experiment_text(const std::string& text, const std::string& source,
                                  const std::vector<std::string>& settings,
                                  proto::Experiment* merged) {
  proto::Experiment e;
  google::protobuf::TextFormat::Parser parser;
  CollectErrors errors;
  google::protobuf::TextFormat::ParseInfoTree tree;
  parser.RecordErrorsTo(&errors);
  parser.WriteLocationsTo(&tree);
  // Allow a partial message here: --set may supply what the file lacks; from_proto checks.
  parser.AllowPartialMessage(true);
  if (!parser.ParseFromString(text, &e)) {
    if (errors.first_line > 0)
      throw ConfigError(source + ":" + std::to_string(errors.first_line), errors.first_message);
    throw ConfigError(source,
                      errors.seen ? errors.first_message : "cannot parse the experiment config");
  }
  std::map<std::string, std::string> set_by;  // field path -> the setting that set it
  for (const std::string& kv : settings) {
    try {
      set_by[set_experiment_field(e, kv)] = kv;
    } catch (const ConfigError& err) {
      throw ConfigError("--set " + kv + ": " + err.field(),
                        std::string(err.what()).substr(err.field().size() + 2));
    }
  }
  if (!e.IsInitialized())
    throw ConfigError(source, "missing required field(s): " + e.InitializationErrorString());
  if (merged) *merged = e;
  try {
    return from_proto(e);
  } catch (const ConfigError& err) {
    // Put the file and line (or the --set) in front of the field's own message.
    const std::string field = err.field();
    const std::string message = std::string(err.what()).substr(err.field().size() + 2);
    const auto it = set_by.find(field);
    if (it != set_by.end()) throw ConfigError("--set " + it->second + ": " + field, message);
    const int line = line_of(tree, e, field);
    throw ConfigError(source + (line > 0 ? ":" + std::to_string(line) : "") + ": " + field,
                      message);
  }
}

std::string experiment_text(const proto::Experiment& e) {
  std::string text;
  google::protobuf::TextFormat::PrintToString(e, &text);
  return text;
}

TrainConfig load_experiment_file(const std::string& path, const std::vector<std::string>& settings,
                                 proto::Experiment* merged) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path, "cannot open the experiment config");
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_experiment_text(ss.str(), path, settings, merged);
}

}  // namespace copo::learner
