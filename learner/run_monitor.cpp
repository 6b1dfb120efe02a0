#include "learner/run_monitor.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <limits>

namespace copo::learner {

namespace {

constexpr double kUnknown = std::numeric_limits<double>::quiet_NaN();
constexpr size_t kMaxRejects = 12;  // the wire bound of Heartbeat.rejects
constexpr size_t kMaxText = 64;     // host names and reasons are cut to this
const auto kRateWindow = std::chrono::seconds(10);

template <typename Duration>
double seconds(Duration d) {
  return std::chrono::duration<double>(d).count();
}
double finite_or_unknown(double x) { return std::isfinite(x) ? x : kUnknown; }
double fraction(double x) { return std::isfinite(x) ? std::clamp(x, 0.0, 1.0) : kUnknown; }

// A heartbeat as the monitor keeps it: strings cut, rejects bounded.
wire::Heartbeat bounded(wire::Heartbeat h) {
  h.host(h.host().substr(0, kMaxText));
  if (h.rejects().size() > kMaxRejects) h.rejects().resize(kMaxRejects);
  for (auto& r : h.rejects()) r.reason(r.reason().substr(0, kMaxText));
  return h;
}

std::string format(const char* fmt, double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, x);
  return buf;
}

std::string duration_text(double s) {
  if (!std::isfinite(s)) return "-";
  const long t = std::lround(s);
  char buf[32];
  if (t >= 3600)
    std::snprintf(buf, sizeof buf, "%ldh%02ldm", t / 3600, t / 60 % 60);
  else if (t >= 60)
    std::snprintf(buf, sizeof buf, "%ldm%02lds", t / 60, t % 60);
  else
    std::snprintf(buf, sizeof buf, "%lds", t);
  return buf;
}

std::string percent(double f) { return std::isfinite(f) ? format("%.0f %%", 100 * f) : "-"; }

std::string hex(uint64_t x) {
  char buf[24];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(x));
  return buf;
}

// Host names and reasons come from peers: control characters are not passed to the terminal.
std::string printable(const std::string& s) {
  std::string out;
  for (unsigned char c : s) out += (c < 0x20 || c == 0x7f) ? '?' : static_cast<char>(c);
  return out.empty() ? "?" : out;
}

std::string rejects_text(const std::map<std::string, uint64_t>& r) {
  if (r.empty()) return "-";
  std::string out;
  for (const auto& [reason, n] : r)
    out += (out.empty() ? "" : ", ") + printable(reason) + " " + std::to_string(n);
  return out;
}

std::string json_string(const std::string& s) {
  std::string out = "\"";
  for (unsigned char c : s) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += static_cast<char>(c);
    } else if (c < 0x20 || c == 0x7f) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", c);
      out += buf;
    } else {
      out += static_cast<char>(c);  // UTF-8 passes; invalid bytes are the peer's problem
    }
  }
  return out + "\"";
}

std::string json_number(double x) { return std::isfinite(x) ? format("%.6g", x) : "null"; }

}  // namespace

void RunMonitor::on_data_available(eprosima::fastdds::dds::DataReader* reader) {
  eprosima::fastdds::dds::SampleInfo info;
  wire::Heartbeat h;
  while (reader->take_next_sample(&h, &info) == ReturnCode_t::RETCODE_OK)
    if (info.valid_data) observe(h, Clock::now());
}

void RunMonitor::observe(const wire::Heartbeat& h, Clock::time_point at) {
  std::lock_guard<std::mutex> lock(mu_);
  if (h.schema_version() != wire::kSchemaVersion || h.run_id() != run_id_ ||
      (h.role() != wire::ACTOR && h.role() != wire::LEARNER)) {
    ++ignored_;
    return;
  }
  Peer* p = nullptr;
  if (h.role() == wire::LEARNER) {
    p = &learner_;
    if (!have_learner_) p->first_heard = at;
    have_learner_ = true;
  } else {
    auto it = actors_.find(h.id());
    if (it == actors_.end()) {
      if (actors_.size() >= max_actors_) {
        ++ignored_;
        return;
      }
      it = actors_.emplace(h.id(), Peer{}).first;
    }
    p = &it->second;
  }
  // A restarted process starts a new history.
  if (p->last.incarnation() != h.incarnation()) p->sent.clear();
  p->last = bounded(h);
  p->last_heard = at;
  p->sent.emplace_back(at, h.fragments_sent());
  while (p->sent.size() > 1 && at - p->sent.front().first > kRateWindow) p->sent.pop_front();
}

bool RunMonitor::heard_whole_run(Clock::time_point now, std::chrono::milliseconds settle) const {
  std::lock_guard<std::mutex> lock(mu_);
  if (!have_learner_ || now - learner_.first_heard < settle) return false;
  uint64_t alive = 0;
  for (const auto& [id, p] : actors_) alive += now - p.last_heard <= actor_timeout_;
  return alive >= learner_.last.actors_alive();
}

RunView RunMonitor::view(Clock::time_point now) const {
  std::lock_guard<std::mutex> lock(mu_);
  RunView v;
  v.run_id = run_id_;
  v.unix_time = seconds(std::chrono::system_clock::now().time_since_epoch());
  v.actor_timeout_s = seconds(actor_timeout_);
  v.ignored = ignored_;
  LearnerView& l = v.learner;
  const wire::Heartbeat& lh = learner_.last;
  if (have_learner_) {
    l.heard = true;
    l.age_s = seconds(now - learner_.last_heard);
    l.alive = now - learner_.last_heard <= actor_timeout_;
    l.finished = lh.finished();
    l.host = lh.host();
    l.pid = lh.pid();
    l.incarnation = lh.incarnation();
    l.iteration = lh.policy_version();
    l.env_steps = lh.env_steps();
    l.target_env_steps = lh.target_env_steps();
    l.env_steps_per_s = finite_or_unknown(lh.env_steps_per_s());
    if (l.env_steps >= l.target_env_steps)
      l.eta_s = 0;
    else if (l.env_steps_per_s > 0)
      l.eta_s = (l.target_env_steps - l.env_steps) / l.env_steps_per_s;
    else
      l.eta_s = kUnknown;
    l.success_rate = fraction(lh.success_rate());
    l.lcf_mean_deg = finite_or_unknown(lh.lcf_mean_deg());
    l.lcf_std_deg = finite_or_unknown(lh.lcf_std_deg());
    l.queued_fragments = lh.queued_fragments();
    l.actors_alive = lh.actors_alive();
    l.rejected = lh.rejected();
    l.busy_fraction = fraction(lh.busy_fraction());
    l.idle_fraction = fraction(lh.idle_fraction());
  }
  std::map<long, ActorView> actors;
  for (const auto& [id, p] : actors_) {
    ActorView& a = actors[id];
    a.id = id;
    a.heard = true;
    a.age_s = seconds(now - p.last_heard);
    a.alive = now - p.last_heard <= actor_timeout_;
    a.host = p.last.host();
    a.pid = p.last.pid();
    a.incarnation = p.last.incarnation();
    a.fragments_sent = p.last.fragments_sent();
    a.env_steps = p.last.env_steps();
    a.policy_version = p.last.policy_version();
    a.env_steps_per_s = a.alive ? finite_or_unknown(p.last.env_steps_per_s()) : 0.0;
    a.busy_fraction = fraction(p.last.busy_fraction());
    const double span = seconds(p.sent.back().first - p.sent.front().first);
    if (!a.alive)
      a.fragments_per_s = 0;
    else if (span >= 1.0 && p.sent.back().second >= p.sent.front().second)
      a.fragments_per_s = (p.sent.back().second - p.sent.front().second) / span;
    else
      a.fragments_per_s = kUnknown;
    // Only of a live actor with a learner heard. The two heartbeats are taken at different
    // times: an actor may already sample with a version newer than the learner's last
    // heartbeat names, which is no lag at all.
    a.has_lag = have_learner_ && a.alive;
    if (a.has_lag)
      a.policy_lag = std::max<long>(
          0, static_cast<long>(static_cast<int64_t>(lh.policy_version() - a.policy_version)));
  }
  // The learner's rejects, also of ids that never sent a heartbeat (forged or broken senders).
  if (have_learner_)
    for (const auto& r : lh.rejects()) {
      ActorView& a = actors[r.actor_id()];
      a.id = r.actor_id();
      a.rejected[r.reason()] += r.count();
    }
  for (auto& [id, a] : actors) v.actors.push_back(std::move(a));
  return v;
}

std::string render_text(const RunView& v) {
  std::string out = "copo_monitor: run " + printable(v.run_id) + " (actor timeout " +
                    format("%.1f s", v.actor_timeout_s) + ")\n";
  const LearnerView& l = v.learner;
  if (!l.heard) {
    out += "learner: not heard yet\n";
  } else {
    const std::string state = l.finished ? "finished" : l.alive ? "alive" : "gone";
    out += "learner  " + printable(l.host) + "  pid " + std::to_string(l.pid) + "  incarnation " +
           hex(l.incarnation) + "  " + state + " (heard " + format("%.1f s", l.age_s) + " ago)\n";
    const double done =
        l.target_env_steps > 0 ? 100.0 * l.env_steps / double(l.target_env_steps) : kUnknown;
    out += "  iteration " + std::to_string(l.iteration) + " = policy version  env steps " +
           std::to_string(l.env_steps) + " / " + std::to_string(l.target_env_steps) + " (" +
           format("%.1f %%", done) + ")  " + format("%.0f", l.env_steps_per_s) +
           " env steps/s  ETA " + duration_text(l.eta_s) + "\n";
    out += "  training success " + format("%.3f", l.success_rate) + "  LCF " +
           format("%.1f", l.lcf_mean_deg) + " deg +- " + format("%.1f", l.lcf_std_deg) +
           " deg  queue " + std::to_string(l.queued_fragments) + " fragments  busy " +
           percent(l.busy_fraction) + "  idle " + percent(l.idle_fraction) + "  rejected " +
           std::to_string(l.rejected) + "\n";
  }
  long alive = 0;
  for (const ActorView& a : v.actors) alive += a.alive;
  out += "actors: " + std::to_string(alive) + " alive here" +
         (l.heard ? ", " + std::to_string(l.actors_alive) + " at the learner" : "") + "\n";
  char line[512];
  std::snprintf(line, sizeof line, "  %6s  %-16s %8s  %-16s  %-14s %7s %6s %5s  %s\n", "id", "host",
                "pid", "incarnation", "state", "frag/s", "busy", "lag", "rejected");
  out += line;
  for (const ActorView& a : v.actors) {
    const std::string state = !a.heard  ? "never heard"
                              : a.alive ? "alive"
                                        : "gone (" + format("%.0f s", a.age_s) + ")";
    const std::string rate =
        a.heard && std::isfinite(a.fragments_per_s) ? format("%.2f", a.fragments_per_s) : "-";
    const std::string lag = a.heard && a.has_lag ? std::to_string(a.policy_lag) : "-";
    std::snprintf(line, sizeof line, "  %6ld  %-16.16s %8s  %-16s  %-14s %7s %6s %5s  %s\n", a.id,
                  a.heard ? printable(a.host).c_str() : "-",
                  a.heard ? std::to_string(a.pid).c_str() : "-",
                  a.heard ? hex(a.incarnation).c_str() : "-", state.c_str(), rate.c_str(),
                  a.heard ? percent(a.busy_fraction).c_str() : "-", lag.c_str(),
                  rejects_text(a.rejected).c_str());
    out += line;
  }
  if (v.ignored > 0)
    out += std::to_string(v.ignored) + " heartbeats of another schema version or run ignored\n";
  return out;
}

std::string render_json(const RunView& v) {
  std::string out = "{\"time\": " + format("%.3f", v.unix_time) +
                    ", \"run_id\": " + json_string(v.run_id) +
                    ", \"actor_timeout_s\": " + json_number(v.actor_timeout_s) + ", \"learner\": ";
  const LearnerView& l = v.learner;
  if (!l.heard) {
    out += "null";
  } else {
    out += "{\"alive\": " + std::string(l.alive ? "true" : "false") +
           ", \"finished\": " + (l.finished ? "true" : "false") +
           ", \"age_s\": " + json_number(l.age_s) + ", \"host\": " + json_string(l.host) +
           ", \"pid\": " + std::to_string(l.pid) + ", \"incarnation\": \"" + hex(l.incarnation) +
           "\", \"iteration\": " + std::to_string(l.iteration) +
           ", \"policy_version\": " + std::to_string(l.iteration) +
           ", \"env_steps\": " + std::to_string(l.env_steps) +
           ", \"target_env_steps\": " + std::to_string(l.target_env_steps) +
           ", \"env_steps_per_s\": " + json_number(l.env_steps_per_s) +
           ", \"eta_s\": " + json_number(l.eta_s) +
           ", \"success_rate\": " + json_number(l.success_rate) +
           ", \"lcf_mean_deg\": " + json_number(l.lcf_mean_deg) +
           ", \"lcf_std_deg\": " + json_number(l.lcf_std_deg) +
           ", \"queued_fragments\": " + std::to_string(l.queued_fragments) +
           ", \"actors_alive\": " + std::to_string(l.actors_alive) +
           ", \"busy_fraction\": " + json_number(l.busy_fraction) +
           ", \"idle_fraction\": " + json_number(l.idle_fraction) +
           ", \"rejected\": " + std::to_string(l.rejected) + "}";
  }
  out += ", \"actors\": [";
  for (size_t i = 0; i < v.actors.size(); ++i) {
    const ActorView& a = v.actors[i];
    out += std::string(i ? ", " : "") + "{\"id\": " + std::to_string(a.id) +
           ", \"heard\": " + (a.heard ? "true" : "false") +
           ", \"alive\": " + (a.alive ? "true" : "false");
    if (a.heard)
      out += ", \"age_s\": " + json_number(a.age_s) + ", \"host\": " + json_string(a.host) +
             ", \"pid\": " + std::to_string(a.pid) + ", \"incarnation\": \"" + hex(a.incarnation) +
             "\", \"fragments_sent\": " + std::to_string(a.fragments_sent) +
             ", \"fragments_per_s\": " + json_number(a.fragments_per_s) +
             ", \"env_steps\": " + std::to_string(a.env_steps) +
             ", \"env_steps_per_s\": " + json_number(a.env_steps_per_s) +
             ", \"busy_fraction\": " + json_number(a.busy_fraction) +
             ", \"policy_version\": " + std::to_string(a.policy_version) +
             ", \"policy_lag\": " + (a.has_lag ? std::to_string(a.policy_lag) : "null");
    out += ", \"rejected\": {";
    bool first = true;
    for (const auto& [reason, n] : a.rejected) {
      out += (first ? "" : ", ") + json_string(reason) + ": " + std::to_string(n);
      first = false;
    }
    out += "}}";
  }
  return out + "], \"ignored_heartbeats\": " + std::to_string(v.ignored) + "}";
}

}  // namespace copo::learner
