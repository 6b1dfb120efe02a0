#include "actor/experiment_config.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "common/config/config_error.h"

namespace copo::learner {
namespace {

std::string error_of(const std::string& text) {
  try {
    parse_experiment_text(text, "x.pbtxt");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(ExperimentConfig, PresetsAndOverrides) {
  const TrainConfig paper =
      parse_experiment_text(R"(scene { name: "roundabout" } algorithm: "copo")", "a");
  EXPECT_EQ(paper.kl_coef, 1.0);
  EXPECT_EQ(paper.neighbourhood_radius, 10.0);
  EXPECT_EQ(paper.env_steps_per_batch, 1024);
  EXPECT_EQ(paper.scene.num_agents, 40);
  EXPECT_EQ(paper.algorithm, Algorithm::kCopo);
  const TrainConfig code = parse_experiment_text(
      R"(preset: "authors-code" scene { name: "intersection" num_agents: 12 } algorithm: "ipo" lr: 1e-4)",
      "b");
  EXPECT_EQ(code.kl_coef, 0.2);
  EXPECT_EQ(code.neighbourhood_radius, 40.0);
  EXPECT_EQ(code.scene.num_agents, 12);
  EXPECT_DOUBLE_EQ(code.lr, 1e-4);
  EXPECT_EQ(code.algorithm, Algorithm::kIpo);
}

TEST(ExperimentConfig, ErrorsNameFileLineAndField) {
  // Unknown field, with its line.
  EXPECT_NE(error_of("scene { name: \"roundabout\" }\nalgorithm: \"copo\"\nlearning_rate: 3\n")
                .find("x.pbtxt:3"),
            std::string::npos);
  EXPECT_NE(error_of("scene { name: \"roundabout\" }\nalgorithm: \"copo\"\nlearning_rate: 3\n")
                .find("learning_rate"),
            std::string::npos);
  // Missing required value.
  EXPECT_NE(error_of("scene { name: \"roundabout\" }\n").find("algorithm"), std::string::npos);
  // Out-of-range value: file, line and field.
  const std::string e =
      error_of("scene { name: \"roundabout\" }\nalgorithm: \"copo\"\n\nclip: 1.5\n");
  EXPECT_NE(e.find("x.pbtxt:4: clip"), std::string::npos) << e;
  // A nested scene field.
  const std::string n =
      error_of("algorithm: \"copo\"\nscene {\n  name: \"roundabout\"\n  num_agents: 99\n}\n");
  EXPECT_NE(n.find("x.pbtxt:4: scene.num_agents"), std::string::npos) << n;
  EXPECT_NE(n.find("spawn capacity 48"), std::string::npos) << n;
  // Unknown names.
  EXPECT_NE(error_of("scene { name: \"highway\" } algorithm: \"copo\"").find("unknown scene name"),
            std::string::npos);
  EXPECT_NE(
      error_of("scene { name: \"roundabout\" } algorithm: \"sac\"").find("x.pbtxt:1: algorithm"),
      std::string::npos);
  EXPECT_NE(error_of("preset: \"fast\" scene { name: \"roundabout\" } algorithm: \"copo\"")
                .find("preset"),
            std::string::npos);
  const std::string g =
      error_of("scene { name: \"roundabout\" }\nalgorithm: \"copo\"\nlcf_gradient: \"exact\"\n");
  EXPECT_NE(g.find("x.pbtxt:3: lcf_gradient"), std::string::npos) << g;
  EXPECT_THROW(load_experiment_file("/nonexistent/x.pbtxt"), ConfigError);
}

TEST(ExperimentConfig, ProtoRoundTrip) {
  TrainConfig c = parse_experiment_text(
      R"(scene { name: "tollgate" } algorithm: "copo_fixed_lcf" lcf_init_degrees: 30)", "c");
  const TrainConfig back = from_proto(to_proto(c));
  EXPECT_EQ(back.scene.scene, "tollgate");
  EXPECT_EQ(back.algorithm, Algorithm::kCopoFixedLcf);
  EXPECT_EQ(back.lcf_init_degrees, 30.0);
  EXPECT_EQ(back.scene.num_agents, c.scene.num_agents);
  EXPECT_EQ(to_proto(back).SerializeAsString(), to_proto(c).SerializeAsString());
}

// Every config shipped in deploy/configs loads (one per scene x algorithm).
TEST(ExperimentConfig, ShippedConfigsLoad) {
  int loaded = 0;
  for (const auto& entry : std::filesystem::directory_iterator(COPO_SOURCE_DIR "/deploy/configs")) {
    if (entry.path().extension() != ".pbtxt") continue;
    EXPECT_NO_THROW(load_experiment_file(entry.path().string())) << entry.path();
    ++loaded;
  }
  // 5 scenes x 6 algorithms, CoPO per-sample on 3, authors-code on 2 + IPO, the Tollgate's
  // MetaDrive rules for CoPO and IPO, the 40 m-radius ablation on the Intersection and the
  // Roundabout, the Roundabout's authors-code IPO control, and CoPO and IPO on road network
  // version 2 in the Roundabout, the Tollgate and the Bottleneck.
  EXPECT_EQ(loaded, 47);
}

// Each ablation differs from the paper preset's config in the neighbourhood radius only.
TEST(ExperimentConfig, RadiusAblationDiffersFromThePaperPresetInTheRadiusOnly) {
  for (const char* scene : {"intersection", "roundabout"}) {
    const std::string base = std::string(COPO_SOURCE_DIR "/deploy/configs/") + scene + "_copo";
    TrainConfig ablation = load_experiment_file(base + "_radius40.pbtxt");
    const TrainConfig paper = load_experiment_file(base + ".pbtxt");
    EXPECT_EQ(ablation.neighbourhood_radius, 40.0) << scene;
    EXPECT_EQ(paper.neighbourhood_radius, 10.0) << scene;
    ablation.neighbourhood_radius = paper.neighbourhood_radius;
    EXPECT_EQ(to_proto(ablation).SerializeAsString(), to_proto(paper).SerializeAsString()) << scene;
  }
}

// The Tollgate variant configs select MetaDrive's rules; the plain ones do not.
TEST(ExperimentConfig, TollgateMetadriveRulesConfigsSelectTheVariant) {
  for (const char* algo : {"copo", "ipo"}) {
    const std::string dir = COPO_SOURCE_DIR "/deploy/configs/tollgate_";
    EXPECT_TRUE(
        load_experiment_file(dir + algo + "_metadrive_rules.pbtxt").scene.tollgate_metadrive_rules);
    EXPECT_FALSE(load_experiment_file(dir + algo + ".pbtxt").scene.tollgate_metadrive_rules);
  }
}

}  // namespace
}  // namespace copo::learner
