// Evaluation metrics and the learning-curve arithmetic, against direct computations.
#include "actor/evaluation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>

#include "learner/local_trainer.h"
#include "learner/progress_curves.h"

namespace copo::learner {
namespace {

TEST(Evaluation, MeanStdIsThePopulationMoments) {
  const MeanStd m = mean_std({1.0, 2.0, 4.0, 9.0});
  EXPECT_DOUBLE_EQ(m.mean, 4.0);
  EXPECT_NEAR(m.std, std::sqrt((9.0 + 4.0 + 0.0 + 25.0) / 4.0), 1e-12);
  EXPECT_EQ(mean_std({}).mean, 0.0);
}

TEST(Evaluation, EpisodeMetricsFollowTheSpecsDefinitions) {
  EpisodeOutcome e;
  using sim::Termination;
  e.ended.add(Termination::kSuccess, 12);
  e.ended.add(Termination::kCrash, 5);
  e.ended.add(Termination::kOutOfRoad, 2);
  e.ended.add(Termination::kMaxStep, 1);
  e.reward_sum = 100;
  EXPECT_EQ(e.ended.total(), 20);
  EXPECT_DOUBLE_EQ(e.ended.rate(Termination::kSuccess), 0.6);
  EXPECT_DOUBLE_EQ(e.ended.rate(Termination::kCrash), 0.25);
  EXPECT_DOUBLE_EQ(e.efficiency(), (12.0 - 5.0 - 2.0) / 1000.0);
  EXPECT_DOUBLE_EQ(e.safety(), -7.0);
  EXPECT_DOUBLE_EQ(e.reward_mean(), 5.0);
  const EvaluationSummary s = summarise({e, EpisodeOutcome{}});
  EXPECT_DOUBLE_EQ(s.success.mean, 0.3);
  EXPECT_DOUBLE_EQ(s.success.std, 0.3);
  EXPECT_DOUBLE_EQ(s.failures.mean, 3.5);
}

TrainConfig small(const std::string& scene, Algorithm algo) {
  TrainConfig c;
  c.scene.scene = scene;
  c.scene.num_agents = 8;
  c.scene.horizon = 300;
  c.scene = sim::resolve_scene_config(c.scene);
  c.algorithm = algo;
  c.hidden = 16;
  return c;
}

TEST(Evaluation, EpisodesAccountForEveryEndedAgentAndAreReproducible) {
  for (Algorithm algo : {Algorithm::kCopo, Algorithm::kIpo}) {
    const TrainConfig c = small("intersection", algo);
    LocalTrainer t(c);
    sim::Scene scene(c.scene);
    Rng a(3), b(3);
    int observed = 0;
    const EpisodeOutcome e =
        run_episode(scene, c, t.policy(), t.lcf(), 17, a,
                    [&](const sim::Scene&, const sim::StepResult&) { ++observed; });
    EXPECT_EQ(observed, e.steps);
    EXPECT_GT(e.ended.total(), 0);
    EXPECT_EQ(e.ended, scene.counts(false).ended);  // the scene's own tally of the episode
    EXPECT_LE(e.ended.total(), e.agents_appeared);
    EXPECT_GE(e.agents_appeared, 8);
    const EpisodeOutcome again = run_episode(scene, c, t.policy(), t.lcf(), 17, b);
    EXPECT_EQ(again.steps, e.steps);
    EXPECT_EQ(again.ended, e.ended);
    EXPECT_EQ(again.reward_sum, e.reward_sum);
  }
}

// Speed and lives, for comparison with the authors' evaluations: the lives against the steps
// between each agent's spawn and its end, counted here from the step results alone.
TEST(Evaluation, DrivingStyleMatchesTheStepRecord) {
  const TrainConfig c = small("roundabout", Algorithm::kIpo);
  LocalTrainer t(c);
  sim::Scene scene(c.scene);
  Rng rng(4);
  std::map<sim::AgentId, int> born;
  long lives = 0, success_lives = 0, successes = 0, ended = 0, steps = 0;
  double speed = 0, top = 0;
  const EpisodeOutcome e = run_episode(
      scene, c, t.policy(), t.lcf(), 91, rng, [&](const sim::Scene&, const sim::StepResult& r) {
        for (const auto& a : r.agents) {
          if (a.spawned) {
            born[a.id] = r.episode_step;
            continue;
          }
          speed += a.info.speed_kmh;
          top = std::max(top, a.info.speed_kmh);
          ++steps;
          if (!a.done) continue;
          // Not seen spawning: spawned by the reset, at step 0.
          const int life = r.episode_step - (born.count(a.id) ? born[a.id] : 0);
          lives += life;
          ++ended;
          if (a.info.termination == sim::Termination::kSuccess) {
            success_lives += life;
            ++successes;
          }
        }
      });
  ASSERT_GT(ended, 0);
  EXPECT_EQ(e.agent_steps, steps);
  EXPECT_NEAR(e.speed_kmh_mean(), speed / steps, 1e-9);
  EXPECT_GT(e.speed_kmh_mean(), 0.0);
  EXPECT_LE(e.speed_kmh_mean(), top);
  EXPECT_DOUBLE_EQ(e.life_mean(), double(lives) / ended);
  EXPECT_DOUBLE_EQ(e.success_life_mean(), successes ? double(success_lives) / successes : 0.0);
  // Every out-of-road ending has a cause, and the shares add up.
  long outs = 0;
  for (long n : e.out_by_cause) outs += n;
  EXPECT_EQ(outs, e.ended.count(sim::Termination::kOutOfRoad));
  EXPECT_EQ(e.out_by_cause[0], 0);
  const EvaluationSummary s = summarise({e, e});
  double shares = 0;
  for (double x : s.out_cause_share) shares += x;
  EXPECT_NEAR(shares, outs > 0 ? 1.0 : 0.0, 1e-12);
  EXPECT_DOUBLE_EQ(s.life.mean, e.life_mean());
  EXPECT_DOUBLE_EQ(s.speed_kmh.std, 0.0);
  EXPECT_DOUBLE_EQ(s.agents.mean, double(e.agents_appeared));
}

TEST(Evaluation, RuleBasedVehiclesAreNotCounted) {
  TrainConfig c = small("roundabout", Algorithm::kIpo);
  c.scene.idm_fraction = 0.5;
  c.scene = sim::resolve_scene_config(c.scene);
  LocalTrainer t(c);
  sim::Scene scene(c.scene);
  Rng rng(1);
  const EpisodeOutcome e = run_episode(scene, c, t.policy(), t.lcf(), 5, rng);
  // The learning agents' outcomes are the scene's tally of learning agents; the rule-based
  // vehicles are tallied apart and never reach the evaluation.
  EXPECT_EQ(scene.counts(false).ended, e.ended);
  EXPECT_EQ(scene.counts(false).spawned, e.agents_appeared);
  EXPECT_GT(scene.counts(true).spawned, 0);
}

TEST(Evaluation, PolicyOfAnotherObservationSizeIsRefused) {
  const TrainConfig c = small("intersection", Algorithm::kIpo);
  nn::Mlp<float> wrong({50, 8, 4});
  sim::Scene scene(c.scene);
  Rng rng(1);
  EXPECT_THROW(run_episode(scene, c, wrong, LcfDistribution{}, 1, rng), std::invalid_argument);
}

TEST(Curves, MovingAverageAndInterpolationMatchDirectSums) {
  const std::vector<double> y = {1, 2, 3, 10, 20};
  const auto m = moving_average(y, 3);
  EXPECT_DOUBLE_EQ(m[0], 1.0);
  EXPECT_DOUBLE_EQ(m[1], 1.5);
  EXPECT_DOUBLE_EQ(m[2], 2.0);
  EXPECT_DOUBLE_EQ(m[3], 5.0);
  EXPECT_DOUBLE_EQ(m[4], 11.0);
  const std::vector<double> x = {0, 10, 30};
  const std::vector<double> v = {0, 1, 3};
  EXPECT_DOUBLE_EQ(interpolate(x, v, 5), 0.5);
  EXPECT_DOUBLE_EQ(interpolate(x, v, 20), 2.0);
  EXPECT_DOUBLE_EQ(interpolate(x, v, -1), 0.0);
  EXPECT_DOUBLE_EQ(interpolate(x, v, 99), 3.0);
}

ProgressTable table(std::vector<std::vector<double>> rows) {
  ProgressTable t;
  t.path = "mem";
  t.columns = {"env_steps", "success_rate", "num_agents"};
  t.rows = std::move(rows);
  return t;
}

TEST(Curves, MeanAndSpreadOverSeedsAndCurriculumPhases) {
  const auto a = table({{0, 0.0, 10}, {100, 0.2, 10}, {200, 0.4, 20}});
  const auto b = table({{0, 0.2, 10}, {100, 0.4, 10}, {200, 0.6, 20}});
  const Curve c = make_curve("x", {a, b}, "success_rate", 1, 3);
  ASSERT_EQ(c.x.size(), 3u);
  EXPECT_DOUBLE_EQ(c.x[1], 100);
  EXPECT_NEAR(c.mean[1], 0.3, 1e-12);
  EXPECT_NEAR(c.hi[1] - c.mean[1], 0.1, 1e-12);
  EXPECT_NEAR(c.mean[1] - c.lo[1], 0.1, 1e-12);
  ASSERT_EQ(c.phase_x.size(), 1u);
  EXPECT_DOUBLE_EQ(c.phase_x[0], 100);
  EXPECT_EQ(c.seeds, 2);
}

TEST(Curves, MalformedCsvIsRefusedWithFileAndLine) {
  const std::string path = ::testing::TempDir() + "/bad_progress.csv";
  std::ofstream(path) << "env_steps,success_rate\n100,0.5\n200,zero\n";
  try {
    ProgressTable::read(path);
    FAIL() << "accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path + ":3"), std::string::npos) << e.what();
  }
  std::ofstream(path) << "env_steps,success_rate\n100\n";
  EXPECT_THROW(ProgressTable::read(path), std::runtime_error);
  EXPECT_THROW(ProgressTable::read(path + ".missing"), std::runtime_error);
}

}  // namespace
}  // namespace copo::learner
