#pragma once
// What copo_eval does, as functions: episodes of a trained population under a setting, the
// three test-figure protocols over a run's checkpoints (learner/eval_protocols.h), and the
// JSON / CSV / trajectory-figure outputs.
#include <string>
#include <vector>

#include "actor/evaluation.h"
#include "learner/policy_export.h"
#include "sim/render/render_session.h"

namespace copo::learner {

struct EvalSettings {
  int episodes = 20;
  uint64_t seed = 0;
  double idm_fraction = 0.0;
  int num_agents = -1;  // -1: the run's
};

// `settings.episodes` episodes with `lcf`, from common episode seeds (differences between
// populations are theirs). Throws std::runtime_error when the policy does not fit the scene.
EvaluationSummary evaluate_population(const TrainedPolicy& p, const LcfDistribution& lcf,
                                      const EvalSettings& settings);

struct ProtocolRow {
  std::string protocol, checkpoints;  // checkpoints: their env steps, ';'-separated
  double success = 0, failures = 0, reward = 0, crash = 0, out_of_road = 0;
  int count = 0;
};

// The protocols ("final", "last3", "authors") over RUN_DIR's final file (checkpoint.bin or
// policy.bin) and its snapshots, each (file, LCF) evaluated once; prints a line per evaluation
// and per protocol. `config_settings` as --set.
std::vector<ProtocolRow> evaluate_run(const std::string& run_dir,
                                      const std::vector<std::string>& protocols,
                                      const EvalSettings& settings,
                                      const std::vector<std::string>& config_settings,
                                      const std::string& label, TrainConfig* config = nullptr);
void append_protocol_csv(const std::string& path, const std::string& run_dir,
                         const std::string& label, const std::string& scene, int episodes,
                         const std::vector<ProtocolRow>& rows);

// One result per rule-based share, for the single-file outputs.
struct FractionResult {
  double idm_fraction = 0;
  EvaluationSummary summary;
};
// evaluate_population at each share of rule-based vehicles, a line printed for each; errors
// name `source`.
std::vector<FractionResult> evaluate_fractions(const TrainedPolicy& p, const EvalSettings& settings,
                                               const std::vector<double>& fractions,
                                               const std::string& label, const std::string& source);
std::string print_result_line(const std::string& label, const std::string& scene,
                              const FractionResult& r, int episodes);
void write_results_json(const std::string& path, const std::string& source, const TrainedPolicy& p,
                        const std::string& label, int episodes,
                        const std::vector<FractionResult>& results);
// The columns of append_results_csv; the file's source stays the last column.
inline constexpr const char* kEvaluationCsvHeader =
    "algorithm,scene,idm_fraction,env_steps,episodes,success_mean,success_std,crash_mean,"
    "out_of_road_mean,max_step_mean,reward_mean,failures_mean,failures_std,efficiency_mean,"
    "safety_mean,speed_kmh_mean,life_steps_mean,success_life_steps_mean,agents_mean,checkpoint\n";
void append_results_csv(const std::string& path, const std::string& source, const TrainedPolicy& p,
                        const std::string& label, int episodes,
                        const std::vector<FractionResult>& results);

struct TrajectoryFigure {
  std::string path;
  int at = 300, window = 25, width = 1600;
};
// A trajectory figure from one more episode (steps at - window .. at + window).
void write_trajectory_figure(const TrainedPolicy& p, const EvalSettings& settings,
                             const TrajectoryFigure& figure);

// copo_render with a trained population driving the agents (stochastic actions and LCF draws,
// as in evaluation, from the request's seed) in the scene it was trained on.
void render_trained(const TrainedPolicy& p, const render::RenderRequest& request);

}  // namespace copo::learner
