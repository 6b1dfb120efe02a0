#pragma once
// copo_monitor's model of a run: RunMonitor collects the heartbeats of one run (it only reads
// them: it publishes nothing and reads no policy or fragment) into a RunView, a snapshot of the
// learner and every actor heard from, rendered as a terminal view or as one JSON line.
// Heartbeats come from anyone who can join the domain: every field is treated as untrusted
// (bounded counts of peers and rejects, non-finite numbers shown as unknown, strings escaped).
#include <chrono>
#include <cstdint>
#include <deque>
#include <map>
#include <mutex>
#include <string>
#include <vector>

#include "common/dds/dds_node.h"
#include "idl/copo.h"

namespace copo::learner {

struct LearnerView {
  bool heard = false, alive = false, finished = false;
  double age_s = 0;  // since its last heartbeat
  std::string host;
  uint64_t pid = 0, incarnation = 0;
  uint64_t iteration = 0;  // its policy version
  uint64_t env_steps = 0, target_env_steps = 0;
  double env_steps_per_s = 0, eta_s = 0;  // eta_s: NaN when unknown
  double success_rate = 0, lcf_mean_deg = 0, lcf_std_deg = 0;
  uint64_t queued_fragments = 0, rejected = 0;
  uint64_t actors_alive = 0;  // as the learner hears them
  double busy_fraction = 0, idle_fraction = 0;
};

struct ActorView {
  long id = 0;
  bool heard = false;  // false: only named in the learner's rejects (a forged or broken sender)
  bool alive = false;
  double age_s = 0;
  std::string host;
  uint64_t pid = 0, incarnation = 0;
  uint64_t fragments_sent = 0, env_steps = 0, policy_version = 0;
  double fragments_per_s = 0;  // over the last 10 s of heartbeats; NaN until 1 s of them
  double env_steps_per_s = 0, busy_fraction = 0;
  bool has_lag = false;  // alive, and the learner was heard
  long policy_lag = 0;   // the learner's policy version minus this actor's (>= 0)
  std::map<std::string, uint64_t> rejected;  // by reason, from the learner's heartbeat
};

struct RunView {
  std::string run_id;
  double unix_time = 0;  // when the view was made
  double actor_timeout_s = 0;
  LearnerView learner;
  std::vector<ActorView> actors;  // by id
  long ignored = 0;               // heartbeats of another schema version or run
};

class RunMonitor : public eprosima::fastdds::dds::DataReaderListener {
 public:
  using Clock = std::chrono::steady_clock;
  RunMonitor(std::string run_id, std::chrono::milliseconds actor_timeout, size_t max_actors = 1024)
      : run_id_(std::move(run_id)), actor_timeout_(actor_timeout), max_actors_(max_actors) {}

  void on_data_available(eprosima::fastdds::dds::DataReader* reader) override;
  // One heartbeat heard at `at` (what the listener does with each; tests call it directly).
  void observe(const wire::Heartbeat& h, Clock::time_point at);
  RunView view(Clock::time_point now) const;
  // True once the learner was heard `settle` ago and every actor it counts alive is heard here
  // (--once waits for it: a monitor that just joined hears the peers one by one).
  bool heard_whole_run(Clock::time_point now, std::chrono::milliseconds settle) const;

 private:
  struct Peer {
    wire::Heartbeat last;
    Clock::time_point first_heard, last_heard;
    std::deque<std::pair<Clock::time_point, uint64_t>> sent;  // (when, fragments_sent)
  };
  std::string run_id_;
  std::chrono::milliseconds actor_timeout_;
  size_t max_actors_;
  mutable std::mutex mu_;
  bool have_learner_ = false;
  Peer learner_;
  std::map<long, Peer> actors_;
  long ignored_ = 0;
};

// The terminal view (a few lines for the learner, one line per actor).
std::string render_text(const RunView& v);
// One JSON object on one line (no newline); unknown numbers are null.
std::string render_json(const RunView& v);

}  // namespace copo::learner
