// One config schema: every field of the experiment proto is settable with "key=value" (the --set
// of every tool), reaches TrainConfig, and comes back in to_proto (what checkpoints and the
// config digest hold). A bad key or value is refused naming the field.
#include <google/protobuf/text_format.h>
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "actor/experiment_config.h"
#include "common/config/config_error.h"
#include "common/config/proto_fields.h"
#include "learner/policy_export.h"
#include "sim/scene_section.h"

namespace copo::learner {
namespace {

using google::protobuf::FieldDescriptor;
using google::protobuf::Message;

// The field at a dotted path of `m` as text ("" when unset).
std::string value_at(const Message& m, const std::string& path) {
  const Message* msg = &m;
  std::string rest = path;
  for (auto dot = rest.find('.'); dot != std::string::npos; dot = rest.find('.')) {
    const FieldDescriptor* f = msg->GetDescriptor()->FindFieldByName(rest.substr(0, dot));
    msg = &msg->GetReflection()->GetMessage(*msg, f);
    rest = rest.substr(dot + 1);
  }
  const FieldDescriptor* f = msg->GetDescriptor()->FindFieldByName(rest);
  if (!msg->GetReflection()->HasField(*msg, f)) return "";
  std::string text;
  google::protobuf::TextFormat::PrintFieldValueToString(*msg, f, -1, &text);
  if (text.size() >= 2 && text.front() == '"') text = text.substr(1, text.size() - 2);
  return text;
}

// Values other than the default that may be valid for a field of this type.
std::vector<std::string> candidates(const FieldDescriptor& f, const std::string& current) {
  switch (f.cpp_type()) {
    case FieldDescriptor::CPPTYPE_BOOL:
      return {current == "true" ? "false" : "true"};
    case FieldDescriptor::CPPTYPE_STRING:
      return {"roundabout",       "ipo",   "authors-code", "fill_in_order",
              "product_of_means", "acted", "eigen",        "fp32"};
    case FieldDescriptor::CPPTYPE_DOUBLE:
    case FieldDescriptor::CPPTYPE_FLOAT: {
      const double v = std::stod(current);
      std::vector<std::string> out;
      for (double x : {v * 0.5, v + 0.25, v - 0.005, 0.5, 20.0})
        if (x != v) out.push_back(std::to_string(x));
      return out;
    }
    default: {
      const long v = std::stol(current);
      return {std::to_string(v + 1), std::to_string(v - 1), std::to_string(v * 2), "0"};
    }
  }
}

TEST(ConfigSchema, EveryProtoFieldIsSettableAndReachesTheCheckpointConfig) {
  const proto::Experiment base =
      to_proto(parse_experiment_text("scene { name: \"intersection\" } algorithm: \"copo\"", "t"));
  const std::vector<std::string> paths = field_paths(*proto::Experiment::descriptor());
  ASSERT_GT(paths.size(), 45u);
  for (const std::string& path : paths) {
    if (path == "preset") continue;  // a name for defaults, not a stored value (below)
    std::vector<const FieldDescriptor*> chain;
    const Message* msg = &base;
    const FieldDescriptor* f = nullptr;
    std::string rest = path;
    while (true) {
      const auto dot = rest.find('.');
      f = msg->GetDescriptor()->FindFieldByName(rest.substr(0, dot));
      if (dot == std::string::npos) break;
      msg = &msg->GetReflection()->GetMessage(*msg, f);
      rest = rest.substr(dot + 1);
    }
    const std::string current = value_at(base, path);
    ASSERT_FALSE(current.empty()) << path << " is not written by to_proto";
    bool reached = false;
    for (const std::string& v : candidates(*f, current)) {
      proto::Experiment e = base;
      if (path == "scene.tollgate_metadrive_rules") {  // the Tollgate's own setting
        e.mutable_scene()->set_name("tollgate");
        e.mutable_scene()->set_num_agents(-1);
      }
      ASSERT_EQ(set_experiment_field(e, path + "=" + v), path);
      TrainConfig c;
      try {
        c = from_proto(e);
      } catch (const ConfigError&) {
        continue;  // not a valid value for this field; try the next
      }
      const std::string back = value_at(to_proto(c), path);
      if (back == current) continue;  // e.g. a name that resolves to the same
      EXPECT_EQ(back, value_at(e, path)) << path;
      reached = true;
      break;
    }
    EXPECT_TRUE(reached) << path << ": no value set through --set reached the config";
  }
  proto::Experiment e = base;
  e.clear_kl_coef();
  set_experiment_field(e, "preset=authors-code");
  EXPECT_DOUBLE_EQ(from_proto(e).kl_coef, 0.2);
}

TEST(ConfigSchema, ShortKeysReachTheSceneSection) {
  proto::Experiment e = to_proto(preset("paper"));
  EXPECT_EQ(set_experiment_field(e, "lidar_range=30"), "scene.lidar_range");
  EXPECT_EQ(set_experiment_field(e, "reward.success_reward=5"), "scene.reward.success_reward");
  EXPECT_EQ(set_experiment_field(e, "scene=roundabout"), "scene.name");
  EXPECT_EQ(set_experiment_field(e, "precision=\"fp32\""), "precision");
  const TrainConfig c = from_proto(e);
  EXPECT_DOUBLE_EQ(c.scene.lidar_range, 30);
  EXPECT_DOUBLE_EQ(c.scene.reward.success_reward, 5);
  EXPECT_EQ(c.scene.scene, "roundabout");
  EXPECT_EQ(c.precision, "fp32");
}

void expect_refused(const std::string& kv, const std::string& field, const std::string& words) {
  try {
    parse_experiment_text("scene { name: \"intersection\" } algorithm: \"copo\"", "test.pbtxt",
                          {kv});
    ADD_FAILURE() << kv << " was accepted";
  } catch (const ConfigError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(field), std::string::npos) << what;
    EXPECT_NE(what.find(words), std::string::npos) << what;
  }
}

TEST(ConfigSchema, BadKeysAndValuesNameTheFieldAndWhatIsAllowed) {
  expect_refused("lidar_rang=30", "lidar_rang", "settable: preset, scene.name");
  expect_refused("num_agents=ten", "scene.num_agents", "expected a whole number");
  expect_refused("seed=-3", "seed", "not negative");
  expect_refused("respawn=yes", "scene.respawn", "true or false");
  expect_refused("lr=fast", "lr", "expected a number");
  expect_refused("lr=nan", "lr", "finite");
  expect_refused("respawn_rule=sometimes", "scene.respawn_rule", "fill_in_order or one_random");
  expect_refused("lcf_gradient=x", "lcf_gradient", "product_of_means, per_minibatch or per_sample");
  expect_refused("scene=moon", "scene", "unknown scene name 'moon' (known: roundabout");
  expect_refused("reward=3", "reward", "unknown setting");
  expect_refused("hidden", "hidden", "key=value");
}

TEST(ConfigSchema, SceneToolsParseTheSameSection) {
  sim::SceneConfig c;
  sim::apply_scene_override(c, "lidar_range=25");
  sim::apply_scene_override(c, "reward.crash_penalty=3");
  sim::apply_scene_override(c, "scene=tollgate");
  EXPECT_DOUBLE_EQ(c.lidar_range, 25);
  EXPECT_DOUBLE_EQ(c.reward.crash_penalty, 3);
  EXPECT_EQ(c.scene, "tollgate");
  try {
    sim::apply_scene_override(c, "lidar=3");
    ADD_FAILURE();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("scene.lidar: unknown setting"), std::string::npos);
  }
  // Every field of the section round-trips through SceneConfig.
  sim::SceneConfig d;
  d.lidar_rays = 36;
  d.physics_dt = 0.01;
  d.reward.out_of_road_penalty = 7;
  sim::SceneConfig back;
  sim::apply_section(sim::to_section(d), back);
  EXPECT_EQ(sim::to_section(back).SerializeAsString(), sim::to_section(d).SerializeAsString());
}

// A field of the scene section (or its reward subsection) that SceneConfig does not map would be
// read nowhere: to_section sets every one of them (sim/scene_section.cpp's field lists).
TEST(ConfigSchema, EveryFieldOfTheSceneSectionIsMapped) {
  const proto::SceneSection s = sim::to_section(sim::SceneConfig{});
  for (const google::protobuf::Message* m :
       {static_cast<const google::protobuf::Message*>(&s),
        static_cast<const google::protobuf::Message*>(&s.reward())}) {
    const auto* d = m->GetDescriptor();
    for (int i = 0; i < d->field_count(); ++i)
      EXPECT_TRUE(m->GetReflection()->HasField(*m, d->field(i)))
          << d->full_name() << "." << d->field(i)->name() << " is not mapped onto SceneConfig";
  }
}

}  // namespace
}  // namespace copo::learner
