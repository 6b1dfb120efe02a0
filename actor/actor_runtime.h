#pragma once
// The simulator actor (copo_actor): steps its scenes with the latest policy it received and
// publishes trajectory fragments. Asynchronous by default: it keeps sampling while the learner
// trains (behaviour log-probs travel with the data), within a run-ahead credit
// (actor/send_credit.h). When the learner runs synchronously it samples exactly its share of the
// batch per policy version. It pauses while the learner is silent (a restarted learner is
// picked up) and returns from run() when the learner announces the end of the run, on stop() or
// a stop signal, or after the learner timeout. When the learner is up but does not hear it, it
// rebuilds its participant as a new incarnation (actor/link_watch.h).
#include <atomic>
#include <cstdint>
#include <string>

#include "actor/train_config.h"
#include "common/dds/dds_node.h"

namespace copo::learner {

struct ActorSettings {
  std::string run_id = "run";
  int actor_id = 0;
  int fragment_length = 0;     // 0: the config's
  int scenes = 0;              // 0: the config's num_envs
  double learner_timeout = 0;  // seconds without a learner before giving up; 0: never
  double learner_silence = 3.0;
  // Seconds the learner may be up without hearing this actor before it reconnects as a new
  // incarnation (actor/link_watch.h); 0: never.
  double link_timeout = 10.0;
  double run_ahead = 2.0;  // batches (this actor's share) it may be ahead; 0: no bound
  dds::DdsOptions dds;
};

struct ActorSummary {
  uint64_t incarnation = 0, fragments_sent = 0, policy_version = 0;
  bool all_acknowledged = false;
};

class Actor {
 public:
  Actor(const ActorSettings& settings, const TrainConfig& config);
  // Samples and sends until the run ends (see above); then waits (bounded) for the learner to
  // acknowledge every fragment.
  ActorSummary run();
  // Makes run() return soon (from any thread).
  void stop() { stop_ = true; }

 private:
  ActorSettings settings_;
  TrainConfig config_;
  uint64_t digest_;
  std::atomic<bool> stop_{false};
};

}  // namespace copo::learner
