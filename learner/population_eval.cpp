#include "learner/population_eval.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

#include "actor/policy_driver.h"
#include "learner/eval_protocols.h"
#include "sim/render/trajectory_renderer.h"

namespace copo::learner {
namespace {

sim::SceneConfig scene_for(const TrainedPolicy& p, const EvalSettings& s) {
  sim::SceneConfig sc = p.config.scene;
  sc.idm_fraction = s.idm_fraction;
  if (s.num_agents > 0) sc.num_agents = s.num_agents;
  return sim::resolve_scene_config(sc);
}

std::string ms_json(const MeanStd& m) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "{\"mean\": %.6g, \"std\": %.6g}", m.mean, m.std);
  return buf;
}

// Opens `path` for appending rows, writing `header` first when the file is new.
std::ofstream open_csv(const std::string& path, const char* header) {
  const bool fresh = !std::filesystem::exists(path) || std::filesystem::file_size(path) == 0;
  if (!fresh) {
    // Appending rows of other columns would misalign every reader of the file.
    std::ifstream in(path);
    std::string first;
    std::getline(in, first);
    if (first + "\n" != header)
      throw std::runtime_error(path + " has other columns than this copo_eval writes (header '" +
                               first + "'): write to a new file");
  }
  std::ofstream out(path, std::ios::app);
  if (!out) throw std::runtime_error("cannot write " + path);
  if (fresh) out << header;
  return out;
}

}  // namespace

EvaluationSummary evaluate_population(const TrainedPolicy& p, const LcfDistribution& lcf,
                                      const EvalSettings& s) {
  const sim::SceneConfig sc = scene_for(p, s);
  sim::Scene scene(sc);
  const int wanted = p.policy.input_size() - (p.config.uses_lcf() ? 1 : 0);
  if (scene.obs_dim() != wanted)
    throw std::runtime_error("its policy expects observations of " + std::to_string(wanted) +
                             " values, " + sc.scene + " gives " + std::to_string(scene.obs_dim()));
  Rng rng(s.seed * 7919ULL + 0xE7A1ULL);
  std::vector<EpisodeOutcome> eps;
  for (int e = 0; e < s.episodes; ++e)
    eps.push_back(
        run_episode(scene, p.config, p.policy, lcf, 1000000007ULL + s.seed * 100003ULL + e, rng));
  return summarise(std::move(eps));
}

std::vector<ProtocolRow> evaluate_run(const std::string& run_dir,
                                      const std::vector<std::string>& protocols,
                                      const EvalSettings& settings,
                                      const std::vector<std::string>& config_settings,
                                      const std::string& label_in, TrainConfig* config) {
  const std::string final_path = run_final_file(run_dir);
  const TrainedPolicy final_policy = load_trained_policy(final_path, config_settings);
  const TrainConfig& c = final_policy.config;
  if (config) *config = c;
  const std::string label = label_in.empty() ? algorithm_name(c.algorithm) : label_in;
  const auto all = list_run_checkpoints(run_dir, final_policy.env_steps);
  const ProgressTable progress = ProgressTable::read(run_dir + "/progress.csv");
  // Each (file, LCF) evaluated once however many protocols select it.
  std::map<std::pair<std::string, bool>, EvaluationSummary> done;
  auto eval = [&](const RunCheckpoint& k, bool with_final_lcf) -> const EvaluationSummary& {
    const auto key = std::make_pair(k.path, with_final_lcf || k.is_final);
    auto it = done.find(key);
    if (it != done.end()) return it->second;
    const TrainedPolicy loaded =
        k.is_final ? TrainedPolicy{} : load_trained_policy(k.path, config_settings);
    const TrainedPolicy& p = k.is_final ? final_policy : loaded;
    EvaluationSummary r =
        evaluate_population(p, with_final_lcf ? final_policy.lcf : p.lcf, settings);
    std::printf("  %s at %ld env steps%s: success %.3f failures/episode %.1f reward %.1f\n",
                k.path.c_str(), k.env_steps, with_final_lcf ? " (final LCF)" : "", r.success.mean,
                r.failures.mean, r.reward.mean);
    std::fflush(stdout);
    return done.emplace(key, std::move(r)).first->second;
  };
  std::vector<ProtocolRow> rows;
  for (const std::string& name : protocols) {
    ProtocolRow row;
    row.protocol = name;
    const bool authors = name == "authors";
    const auto chosen = name == "final"   ? select_last(all, 1)
                        : name == "last3" ? select_last(all, 3)
                                          : select_authors(all, progress);
    const EvaluationSummary* best = nullptr;
    for (const RunCheckpoint& k : chosen) {
      const EvaluationSummary& r = eval(k, authors);
      row.checkpoints += (row.checkpoints.empty() ? "" : ";") + std::to_string(k.env_steps);
      if (authors) {
        if (!best || r.success.mean > best->success.mean) best = &r;
        continue;
      }
      row.success += r.success.mean;
      row.failures += r.failures.mean;
      row.reward += r.reward.mean;
      row.crash += r.crash.mean;
      row.out_of_road += r.out_of_road.mean;
      ++row.count;
    }
    if (authors && best) {
      row.success = best->success.mean;
      row.failures = best->failures.mean;
      row.reward = best->reward.mean;
      row.crash = best->crash.mean;
      row.out_of_road = best->out_of_road.mean;
      row.count = static_cast<int>(chosen.size());
    } else if (row.count > 0) {
      for (double* v : {&row.success, &row.failures, &row.reward, &row.crash, &row.out_of_road})
        *v /= row.count;
    }
    std::printf(
        "%s %s %s | %d checkpoint(s) (%s env steps) x %d episodes | success %.3f crash %.3f out "
        "%.3f | failures/episode %.1f | reward %.1f\n",
        label.c_str(), c.scene.scene.c_str(), name.c_str(), static_cast<int>(chosen.size()),
        row.checkpoints.c_str(), settings.episodes, row.success, row.crash, row.out_of_road,
        row.failures, row.reward);
    std::fflush(stdout);
    rows.push_back(row);
  }
  return rows;
}

void append_protocol_csv(const std::string& path, const std::string& run_dir,
                         const std::string& label, const std::string& scene, int episodes,
                         const std::vector<ProtocolRow>& rows) {
  std::ofstream out = open_csv(path,
                               "run,algorithm,scene,protocol,checkpoints,episodes,success,crash,"
                               "out_of_road,failures,reward\n");
  for (const ProtocolRow& r : rows)
    out << run_dir << ',' << label << ',' << scene << ',' << r.protocol << ',' << r.checkpoints
        << ',' << episodes << ',' << r.success << ',' << r.crash << ',' << r.out_of_road << ','
        << r.failures << ',' << r.reward << '\n';
}

std::vector<FractionResult> evaluate_fractions(const TrainedPolicy& p, const EvalSettings& s,
                                               const std::vector<double>& fractions,
                                               const std::string& label,
                                               const std::string& source) {
  std::vector<FractionResult> results;
  for (double f : fractions) {
    EvalSettings at = s;
    at.idm_fraction = f;
    try {
      results.push_back({f, evaluate_population(p, p.lcf, at)});
    } catch (const std::runtime_error& e) {
      throw std::runtime_error(source + ": " + e.what());
    }
    print_result_line(label, p.config.scene.scene, results.back(), s.episodes);
  }
  return results;
}

std::string print_result_line(const std::string& label, const std::string& scene,
                              const FractionResult& f, int episodes) {
  const EvaluationSummary& r = f.summary;
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "%s %s idm %.2f | %d episodes | success %.3f±%.3f crash %.3f±%.3f out %.3f±%.3f "
                "max-step %.3f | reward %.1f±%.1f | failures/episode %.1f±%.1f | efficiency %.4f "
                "| safety %.1f | speed %.1f km/h, life %.0f steps, %.0f agents",
                label.c_str(), scene.c_str(), f.idm_fraction, episodes, r.success.mean,
                r.success.std, r.crash.mean, r.crash.std, r.out_of_road.mean, r.out_of_road.std,
                r.max_step.mean, r.reward.mean, r.reward.std, r.failures.mean, r.failures.std,
                r.efficiency.mean, r.safety.mean, r.speed_kmh.mean, r.life.mean, r.agents.mean);
  std::string line = buf;
  if (r.out_of_road.mean > 0) {
    line += " | out of road:";
    for (int c = 1; c < sim::kOutOfRoadCauses; ++c) {
      std::snprintf(buf, sizeof buf, " %s %.2f",
                    sim::out_of_road_cause_name(sim::OutOfRoadCause(c)), r.out_cause_share[c]);
      line += buf;
    }
  }
  std::printf("%s\n", line.c_str());
  std::fflush(stdout);
  return line;
}

void write_results_json(const std::string& path, const std::string& source, const TrainedPolicy& p,
                        const std::string& label, int episodes,
                        const std::vector<FractionResult>& results) {
  std::ostringstream j;
  j << "{\"checkpoint\": \"" << source << "\", \"scene\": \"" << p.config.scene.scene
    << "\", \"algorithm\": \"" << label << "\", \"env_steps\": " << p.env_steps
    << ", \"iteration\": " << p.iteration << ", \"episodes\": " << episodes << ", \"results\": [";
  for (size_t k = 0; k < results.size(); ++k) {
    const auto& r = results[k].summary;
    j << (k ? ", " : "") << "{\"idm_fraction\": " << results[k].idm_fraction
      << ", \"success\": " << ms_json(r.success) << ", \"crash\": " << ms_json(r.crash)
      << ", \"out_of_road\": " << ms_json(r.out_of_road)
      << ", \"max_step\": " << ms_json(r.max_step) << ", \"reward\": " << ms_json(r.reward)
      << ", \"efficiency\": " << ms_json(r.efficiency) << ", \"safety\": " << ms_json(r.safety)
      << ", \"failures\": " << ms_json(r.failures) << ", \"speed_kmh\": " << ms_json(r.speed_kmh)
      << ", \"life_steps\": " << ms_json(r.life)
      << ", \"success_life_steps\": " << ms_json(r.success_life)
      << ", \"agents\": " << ms_json(r.agents) << ", \"out_of_road_causes\": {";
    for (int c = 1; c < sim::kOutOfRoadCauses; ++c)
      j << (c > 1 ? ", " : "") << '"' << sim::out_of_road_cause_name(sim::OutOfRoadCause(c))
        << "\": " << r.out_cause_share[c];
    j << "}}";
  }
  j << "]}\n";
  std::ofstream out(path);
  if (!(out << j.str())) throw std::runtime_error("cannot write " + path);
}

void append_results_csv(const std::string& path, const std::string& source, const TrainedPolicy& p,
                        const std::string& label, int episodes,
                        const std::vector<FractionResult>& results) {
  std::ofstream out = open_csv(path, kEvaluationCsvHeader);
  for (const auto& [f, r] : results)
    out << label << ',' << p.config.scene.scene << ',' << f << ',' << p.env_steps << ',' << episodes
        << ',' << r.success.mean << ',' << r.success.std << ',' << r.crash.mean << ','
        << r.out_of_road.mean << ',' << r.max_step.mean << ',' << r.reward.mean << ','
        << r.failures.mean << ',' << r.failures.std << ',' << r.efficiency.mean << ','
        << r.safety.mean << ',' << r.speed_kmh.mean << ',' << r.life.mean << ','
        << r.success_life.mean << ',' << r.agents.mean << ',' << source << '\n';
}

void write_trajectory_figure(const TrainedPolicy& p, const EvalSettings& settings,
                             const TrajectoryFigure& fig) {
  sim::Scene s(scene_for(p, settings));
  render::TrajectoryWindow rec;
  rec.first_step = fig.at - fig.window;
  Rng rng(settings.seed * 7919ULL + 0x7EA7ULL);
  run_episode(
      s, p.config, p.policy, p.lcf, 2000000011ULL + settings.seed, rng,
      [&](const sim::Scene& scene, const sim::StepResult& r) {
        if (r.episode_step >= fig.at - fig.window && r.episode_step <= fig.at + fig.window) {
          rec.snapshots.emplace_back();
          scene.vehicles(rec.snapshots.back());
        }
      });
  if (static_cast<int>(rec.snapshots.size()) <= fig.window)
    throw std::runtime_error("--trajectory: the episode ended before step " +
                             std::to_string(fig.at) + "; lower --at");
  rec.centre_index = fig.window;
  render::TrajectoryOptions opt;
  opt.width_px = fig.width;
  render::render_trajectory_png(s.network(), rec, fig.path, opt);
  std::printf("wrote %s (steps %d-%d of an evaluation episode)\n", fig.path.c_str(), rec.first_step,
              rec.first_step + static_cast<int>(rec.snapshots.size()) - 1);
}

void render_trained(const TrainedPolicy& p, const render::RenderRequest& request) {
  if (!request.scene_name.empty() && request.scene_name != p.config.scene.scene)
    throw std::runtime_error("the policy was trained on " + p.config.scene.scene + ", not on " +
                             request.scene_name);
  Rng rng(request.seed ^ 0x5eedULL);
  const sim::SceneConfig& scene = p.config.scene;
  const int obs_dim = sim::scene_spec(scene.scene).observation.dim(scene.lidar_rays);
  PolicyDriver driver(p.config, p.policy, p.lcf, obs_dim, rng);
  // Each call adopts the last result's newcomers (the reset's at t = 0), then acts.
  render::render_session(request, &scene,
                         [&](const sim::Scene& s, int, std::vector<sim::AgentAction>& actions) {
                           driver.adopt(s.last());
                           driver.act(s.last(), actions);
                         });
}

}  // namespace copo::learner
