// The sampling layout (actor/sampler.h): batch sizes, cuts at fragment ends, the scenes' turn
// order, the single-scene layout as before, checkpoints of every scene, and old configs.
#include "actor/sampler.h"

#include <gtest/gtest.h>

#include "actor/experiment_config.h"
#include "common/config/config_error.h"
#include "learner/checkpoint.h"
#include "learner/local_trainer.h"
#include "learner/progress_log.h"

namespace copo::learner {
namespace {

TrainConfig layout_config(int envs, int fragment, int batch) {
  TrainConfig c;
  c.scene.scene = "intersection";
  c.scene.num_agents = 6;
  c.scene = sim::resolve_scene_config(c.scene);
  c.algorithm = Algorithm::kCopo;
  c.env_steps_per_batch = batch;
  c.num_envs = envs;
  c.fragment_length = fragment;
  c.hidden = 16;
  c.minibatch = 64;
  c.sgd_epochs = 1;
  return c;
}

TEST(SamplingLayout, ABatchIsWholeRoundsOfFragments) {
  TrainConfig c;  // the defaults: the authors' 4 x 200 with 1024 asked for
  EXPECT_EQ(c.num_envs, 4);
  EXPECT_EQ(c.fragment_steps(), 200);
  EXPECT_EQ(c.batch_env_steps(), 1600);
  EXPECT_EQ(layout_config(2, 50, 200).batch_env_steps(), 200);
  EXPECT_EQ(layout_config(2, 50, 201).batch_env_steps(), 300);
  EXPECT_EQ(layout_config(1, 0, 1024).batch_env_steps(), 1024);  // the first layout
  EXPECT_EQ(layout_config(3, 0, 100).fragment_steps(), 34);      // the batch split over scenes
  EXPECT_EQ(layout_config(3, 0, 100).batch_env_steps(), 102);
  TrainConfig bad = layout_config(0, 50, 200);
  EXPECT_THROW(validate(bad), ConfigError);
  bad = layout_config(2, -1, 200);
  EXPECT_THROW(validate(bad), ConfigError);
}

TEST(SamplingLayout, EndingsAreCountedPerScene) {
  const TrainConfig c = layout_config(2, 250, 1000);  // long enough for lives to end
  LocalTrainer t(c);
  Sampler a(c), b(c);
  Batch batch;
  a.collect_batch(t.policy(), t.lcf(), batch);
  ASSERT_GT(batch.metrics.ended.total(), 0) << "no life ended: the split is not exercised";
  // Scene 0 and scene 1, summing to the batch's endings.
  ASSERT_EQ(batch.metrics.ended_by_source.size(), 2u);
  sim::TerminationTally sum;
  for (const auto& [source, tally] : batch.metrics.ended_by_source) {
    EXPECT_TRUE(source == 0 || source == 1) << source;
    sum += tally;
  }
  EXPECT_EQ(sum, batch.metrics.ended);
  // Each scene's count is its own fragments': the same sampler fragment by fragment.
  sim::TerminationTally scene[2];
  Batch fragment;
  for (int k = 0; k < 4; ++k) {
    b.collect_fragment(t.policy(), t.lcf(), fragment);
    ASSERT_EQ(fragment.metrics.ended_by_source.size(), 1u);
    EXPECT_EQ(fragment.metrics.ended_by_source.begin()->first, k % 2);
    scene[k % 2] += fragment.metrics.ended;
  }
  EXPECT_EQ(batch.metrics.ended_by_source.at(0), scene[0]);
  EXPECT_EQ(batch.metrics.ended_by_source.at(1), scene[1]);
}

TEST(SamplingLayout, SegmentsAreCutAtFragmentEndsAndScenesTakeTurns) {
  const TrainConfig c = layout_config(2, 25, 100);
  LocalTrainer t(c);
  Sampler a(c), b(c);
  Batch batch;
  a.collect_batch(t.policy(), t.lcf(), batch);
  EXPECT_EQ(batch.env_steps, 100);
  EXPECT_EQ(a.next_env(), 0);  // two whole rounds
  int cut = 0;
  for (const Segment& s : batch.segments) {
    EXPECT_LE(s.length, 25);
    cut += !s.terminated;
  }
  EXPECT_GT(cut, 0);
  // The same batch, fragment by fragment in turn: scene 0, 1, 0, 1, concatenated.
  Batch joined, fragment;
  for (int k = 0; k < 4; ++k) {
    EXPECT_EQ(b.next_env(), k % 2);
    b.collect_fragment(t.policy(), t.lcf(), fragment);
    EXPECT_EQ(fragment.env_steps, 25);
    append_batch(joined, fragment);
  }
  ASSERT_EQ(joined.size(), batch.size());
  EXPECT_EQ(joined.obs, batch.obs);
  EXPECT_EQ(joined.actions, batch.actions);
  EXPECT_EQ(joined.rewards[kNeighbourhood], batch.rewards[kNeighbourhood]);
  EXPECT_EQ(joined.segments.size(), batch.segments.size());
  // The two scenes are different streams: their first fragments differ.
  Sampler s0(c);
  Batch f0, f1;
  s0.collect_fragment(t.policy(), t.lcf(), f0);
  s0.collect_fragment(t.policy(), t.lcf(), f1);
  EXPECT_NE(f0.actions.leftCols(2), f1.actions.leftCols(2));
}

TEST(SamplingLayout, OneSceneIsTheFirstLayoutBitForBit) {
  const TrainConfig c = layout_config(1, 0, 80);
  LocalTrainer t(c);
  Sampler s(c);
  RolloutCollector direct(c);
  direct.set_steps_per_collect(80);
  Batch a, b;
  for (int k = 0; k < 2; ++k) {
    s.collect_batch(t.policy(), t.lcf(), a);
    direct.collect(t.policy(), t.lcf(), b);
    ASSERT_EQ(a.size(), b.size());
    EXPECT_EQ(a.obs, b.obs);
    EXPECT_EQ(a.logp, b.logp);
  }
}

TEST(SamplingLayout, CheckpointsKeepEveryScenesSamplingState) {
  TrainConfig c = layout_config(3, 20, 60);
  c.max_env_steps = 10000;
  LocalTrainer a(c);
  a.train_iteration();
  const proto::Checkpoint ck = a.checkpoint();
  EXPECT_EQ(ck.more_sampler_rngs_size(), 2);
  LocalTrainer b(c);
  b.restore(ck);
  const auto sa = a.sampler().state(), sb = b.sampler().state();
  ASSERT_EQ(sa.size(), 3u);
  for (size_t k = 0; k < 3; ++k) {
    for (int w = 0; w < 4; ++w) EXPECT_EQ(sa[k].rng.words[w], sb[k].rng.words[w]) << "scene " << k;
    EXPECT_EQ(sa[k].next_episode_seed, sb[k].next_episode_seed);
  }
  // Resumed, both go on identically.
  LocalTrainer a2(c);
  a2.restore(ck);
  EXPECT_EQ(parameter_digest(b.policy()), parameter_digest(a2.policy()));
  b.train_iteration();
  a2.train_iteration();
  EXPECT_EQ(parameter_digest(b.policy()), parameter_digest(a2.policy()));
  // Another layout (or another rule) refuses the checkpoint, naming the setting.
  TrainConfig other = c;
  other.num_envs = 2;
  LocalTrainer d(other);
  try {
    d.restore(ck);
    FAIL() << "restored a 3-scene checkpoint into a 2-scene run";
  } catch (const CheckpointError& e) {
    EXPECT_NE(std::string(e.what()).find("num_envs"), std::string::npos) << e.what();
  }
  TrainConfig longer = c;
  longer.max_env_steps = 20000;  // a longer budget is a resume, not another run
  LocalTrainer e(longer);
  EXPECT_NO_THROW(e.restore(ck));
}

TEST(SavedConfigs, FieldsOlderCheckpointsLackKeepTheirOldValues) {
  // A config as a checkpoint of the first layout wrote it: none of the later fields.
  proto::Experiment old = to_proto(layout_config(1, 0, 1024));
  old.clear_lcf_gradient();
  old.clear_neighbourhood();
  old.clear_num_envs();
  old.clear_fragment_length();
  old.mutable_scene()->clear_respawn_rule();
  old.mutable_scene()->clear_spawn_at_rest();
  old.mutable_scene()->clear_lidar_sees_every_height();
  old.mutable_scene()->clear_detectors_start_ahead();
  old.mutable_scene()->clear_spawn_slots_from_road_start();
  old.mutable_scene()->clear_uniform_vehicles();
  old.mutable_scene()->clear_line_contact_at_centre();
  old.mutable_scene()->clear_road_network_version();
  old.mutable_scene()->clear_yaw_rate_from_body();
  old.mutable_scene()->clear_next_checkpoint_at_road_centre();
  const TrainConfig saved = from_saved_proto(old);
  // The scene as it was before it followed MetaDrive 0.2.5 in these (tests/fidelity).
  EXPECT_TRUE(saved.scene.spawn_at_rest);
  EXPECT_TRUE(saved.scene.lidar_sees_every_height);
  EXPECT_TRUE(saved.scene.detectors_start_ahead);
  EXPECT_TRUE(saved.scene.spawn_slots_from_road_start);
  EXPECT_TRUE(saved.scene.uniform_vehicles);
  EXPECT_TRUE(saved.scene.line_contact_at_centre);
  EXPECT_EQ(saved.scene.road_network_version, 1);
  EXPECT_TRUE(saved.scene.yaw_rate_from_body);
  EXPECT_TRUE(saved.scene.next_checkpoint_at_road_centre);
  EXPECT_EQ(saved.lcf_gradient, "product_of_means");
  EXPECT_EQ(saved.neighbourhood, "acted");
  EXPECT_EQ(saved.scene.respawn_rule, "fill_in_order");
  EXPECT_EQ(saved.num_envs, 1);
  EXPECT_EQ(saved.batch_env_steps(), 1024);
  // The same message as a new config takes today's defaults.
  const TrainConfig fresh = from_proto(old);
  EXPECT_EQ(fresh.lcf_gradient, "per_minibatch");
  EXPECT_EQ(fresh.neighbourhood, "active_after_step");
  EXPECT_EQ(fresh.scene.respawn_rule, "one_random");
  EXPECT_FALSE(fresh.scene.spawn_at_rest || fresh.scene.lidar_sees_every_height ||
               fresh.scene.detectors_start_ahead || fresh.scene.spawn_slots_from_road_start ||
               fresh.scene.uniform_vehicles || fresh.scene.line_contact_at_centre ||
               fresh.scene.yaw_rate_from_body || fresh.scene.next_checkpoint_at_road_centre);
  EXPECT_EQ(fresh.scene.road_network_version, sim::kLatestRoadNetwork);
  EXPECT_EQ(fresh.num_envs, 4);
  EXPECT_NE(training_difference(saved, fresh), "");
  // Written fields are kept as written.
  const TrainConfig now = layout_config(2, 50, 200);
  EXPECT_EQ(training_difference(from_saved_proto(to_proto(now)), now), "");
  EXPECT_EQ(training_difference(saved, saved), "");
}

TEST(Presets, AuthorsCodeKeepsCrashedCarsFor25Steps) {
  EXPECT_EQ(preset("authors-code").scene.delay_done, 25);
  EXPECT_EQ(preset("paper").scene.delay_done, 10);
  const TrainConfig c = parse_experiment_text(
      "preset: \"authors-code\"\nscene { name: \"intersection\" }\nalgorithm: \"copo\"\n", "x");
  EXPECT_EQ(c.scene.delay_done, 25);
  EXPECT_EQ(c.batch_env_steps(), 1600);
}

}  // namespace
}  // namespace copo::learner
