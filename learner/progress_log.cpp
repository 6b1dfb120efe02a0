#include "learner/progress_log.h"

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace copo::learner {

namespace {

const char* kHeader =
    "iteration,env_steps,agent_steps,agents_ended,success_rate,crash_rate,out_of_road_rate,"
    "max_step_rate,episode_reward_mean,lcf_mean_deg,lcf_std_deg,kl,kl_coef,policy_loss,"
    "value_loss_individual,value_loss_neighbourhood,value_loss_global,lcf_s,samples_per_s,"
    "env_steps_per_s,sample_s,update_s,elapsed_s,num_agents,fragments,rejected,"
    "actors_alive,policy_lag,ratio_dev_p50,ratio_dev_p99,behaviour_ratio_dev_p99,"
    "learner_idle_s,learner_busy_s,actor_busy_fraction";

// A progress.csv written before columns were added (they are only ever appended): rewritten
// with today's header, its rows padded with 0 for the new columns, atomically.
void upgrade_columns(const std::string& path) {
  std::ifstream in(path);
  std::string header;
  if (!std::getline(in, header) || header == kHeader) return;
  const std::string now = kHeader;
  if (now.compare(0, header.size(), header) != 0 || now[header.size()] != ',')
    throw std::runtime_error(path + ": its columns are not a leading part of today's (" + header +
                             ")");
  const long added = std::count(now.begin() + header.size(), now.end(), ',');
  std::string pad;
  for (long k = 0; k < added; ++k) pad += ",0";
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::trunc);
    out << now << '\n';
    for (std::string line; std::getline(in, line);)
      if (!line.empty()) out << line << pad << '\n';
    if (!out.flush()) throw std::runtime_error("cannot write " + tmp);
  }
  std::filesystem::rename(tmp, path);
}

}  // namespace

ProgressLog::ProgressLog(const std::string& path, bool append) : path_(path) {
  const bool resume = append && std::filesystem::exists(path);
  if (resume) upgrade_columns(path);
  out_.open(path, resume ? std::ios::app : std::ios::trunc);
  if (!out_) throw std::runtime_error("cannot write " + path);
  if (!resume) out_ << kHeader << '\n';
}

void ProgressLog::row(const IterationStats& s, const ProgressExtras& x) {
  using sim::Termination;
  const auto& m = s.metrics;
  const long ended = m.ended.total();
  const double reward_mean = ended > 0 ? m.reward_sum / ended : 0.0;
  const double iter_s = std::max(1e-9, s.sample_seconds + s.update_seconds);
  out_ << s.iteration << ',' << s.env_steps << ',' << s.agent_steps << ',' << ended << ','
       << m.ended.rate(Termination::kSuccess) << ',' << m.ended.rate(Termination::kCrash) << ','
       << m.ended.rate(Termination::kOutOfRoad) << ',' << m.ended.rate(Termination::kMaxStep) << ','
       << reward_mean << ',' << s.lcf_mean_deg << ',' << s.lcf_std_deg << ',' << s.mean_kl << ','
       << s.kl_coef << ',' << s.policy_loss << ',' << s.value_loss[0] << ',' << s.value_loss[1]
       << ',' << s.value_loss[2] << ',' << s.lcf_s << ',' << s.batch_agent_steps / iter_s << ','
       << x.env_steps_per_s << ',' << s.sample_seconds << ',' << s.update_seconds << ','
       << x.elapsed_s << ',' << x.num_agents << ',' << x.fragments << ',' << x.rejected << ','
       << x.actors_alive << ',' << x.policy_lag << ',' << s.ratio_dev_p50 << ',' << s.ratio_dev_p99
       << ',' << s.behaviour_ratio_dev_p99 << ',' << x.idle_s << ','
       << (x.busy_s >= 0 ? x.busy_s : s.sample_seconds + s.update_seconds) << ','
       << x.actor_busy_fraction << '\n';
  out_.flush();
  if (!out_) throw std::runtime_error("cannot write " + path_);
}

std::string clock_text(double seconds) {
  const long s = static_cast<long>(std::max(0.0, seconds));
  char buf[32];
  if (s >= 3600)
    std::snprintf(buf, sizeof buf, "%ldh%02ldm", s / 3600, (s / 60) % 60);
  else
    std::snprintf(buf, sizeof buf, "%ldm%02lds", s / 60, s % 60);
  return buf;
}

std::string progress_line(const IterationStats& s, const ProgressExtras& x, bool distributed) {
  using sim::Termination;
  const auto& m = s.metrics;
  const long ended = m.ended.total();
  const double reward_mean = ended > 0 ? m.reward_sum / ended : 0.0;
  const double eta = (x.max_env_steps - s.env_steps) / std::max(x.env_steps_per_s, 1e-9);
  char lcf[32] = "lcf      -    ";  // IPO and the other baselines have none
  if (s.has_lcf) std::snprintf(lcf, sizeof lcf, "lcf %5.1f±%4.1f°", s.lcf_mean_deg, s.lcf_std_deg);
  char buf[512];
  int n = std::snprintf(
      buf, sizeof buf,
      "iter %4ld | env %8ld/%ld | success %.3f crash %.3f out %.3f (%ld ended) | reward %7.2f | "
      "%s | kl %.4f | %6.0f env steps/s",
      s.iteration, s.env_steps, x.max_env_steps, m.ended.rate(Termination::kSuccess),
      m.ended.rate(Termination::kCrash), m.ended.rate(Termination::kOutOfRoad), ended, reward_mean,
      lcf, s.mean_kl, x.env_steps_per_s);
  if (distributed && n > 0 && n < static_cast<int>(sizeof buf))
    n += std::snprintf(buf + n, sizeof buf - n,
                       " | lag %.1f | actors %d | fragments %ld, rejected %ld", x.policy_lag,
                       x.actors_alive, x.fragments, x.rejected);
  if (n > 0 && n < static_cast<int>(sizeof buf))
    std::snprintf(buf + n, sizeof buf - n, " | elapsed %s | ETA %s",
                  clock_text(x.elapsed_s).c_str(), clock_text(eta).c_str());
  return buf;
}

uint64_t parameter_digest(const nn::Mlp<float>& net) {
  uint64_t h = 1469598103934665603ULL;
  const auto& p = net.params();
  const auto* bytes = reinterpret_cast<const unsigned char*>(p.data());
  for (size_t i = 0; i < static_cast<size_t>(p.size()) * sizeof(float); ++i) {
    h ^= bytes[i];
    h *= 1099511628211ULL;
  }
  return h;
}

}  // namespace copo::learner
