#pragma once
// Liveness of a run's processes. Each process publishes a Heartbeat twice a second from its own
// thread (HeartbeatPublisher), so a learner deep in an update or an actor in a long fragment
// still counts as alive. PeerMonitor listens on the transport thread and records when each peer
// (role, id) was last heard from: "actors alive" is those heard from within a timeout — seconds,
// where DDS's own participant lease takes 20 s to notice a killed process.
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <map>
#include <mutex>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "common/dds/dds_node.h"
#include "idl/copo.h"

namespace copo::learner {

// A random number per process (mixed with the pid): tells a restarted process from the old one.
uint64_t new_incarnation();
// This machine's host name ("" when unknown).
std::string host_name();

class HeartbeatPublisher {
 public:
  // `base` fills the fixed fields (run id, role, id, config digest, incarnation); the host name
  // and pid are filled here. The publisher keeps writing until destroyed or finish() is called.
  HeartbeatPublisher(eprosima::fastdds::dds::DataWriter* writer, const wire::Heartbeat& base,
                     std::chrono::milliseconds period = std::chrono::milliseconds(500));
  ~HeartbeatPublisher();
  HeartbeatPublisher(const HeartbeatPublisher&) = delete;
  HeartbeatPublisher& operator=(const HeartbeatPublisher&) = delete;

  void set_policy_version(uint64_t v) {
    update([&](wire::Heartbeat& h) { h.policy_version(v); });
  }
  void set_fragments_sent(uint64_t n) {
    update([&](wire::Heartbeat& h) { h.fragments_sent(n); });
  }
  void set_env_steps_per_s(double r) {
    update([&](wire::Heartbeat& h) { h.env_steps_per_s(r); });
  }
  void set_busy_fraction(double f) {
    update([&](wire::Heartbeat& h) { h.busy_fraction(f); });
  }
  // Edits the fields sent from now on, from any thread (the learner's progress, the actor's).
  template <typename Edit>
  void update(Edit edit) {
    std::lock_guard<std::mutex> lock(state_mu_);
    edit(state_);
  }
  // Stops the thread and sends a last heartbeat with `finished` set several times (the topic is
  // best-effort), so that actors learn the run is over rather than that the learner is gone.
  void finish();

 private:
  void send(bool finished);
  void loop();

  eprosima::fastdds::dds::DataWriter* writer_;
  std::chrono::milliseconds period_;
  std::mutex state_mu_;
  wire::Heartbeat state_;  // the next heartbeat
  std::mutex mu_;
  std::condition_variable cv_;
  bool stopping_ = false;
  std::thread thread_;
};

struct PeerStatus {
  wire::Role role = wire::ACTOR;
  long id = 0;
  std::chrono::steady_clock::time_point last_heard;
  wire::Heartbeat last;
  bool alive = false;  // as of the last changes() call
};

// Must outlive the DdsNode whose reader it listens to (declare it before the node).
class PeerMonitor : public eprosima::fastdds::dds::DataReaderListener {
 public:
  PeerMonitor(std::string run_id, uint64_t config_digest)
      : run_id_(std::move(run_id)), digest_(config_digest) {}

  void on_data_available(eprosima::fastdds::dds::DataReader* reader) override;

  // Number of peers of `role` heard from within `timeout`.
  int alive(wire::Role role, std::chrono::milliseconds timeout) const;
  // The ids of those peers (the same rule as alive()).
  std::set<long> alive_ids(wire::Role role, std::chrono::milliseconds timeout) const;
  // True once the learner announced the end of the run.
  bool learner_finished() const;
  // Peers that came up or went silent since the last call, as log lines ("actor 3 up", "actor 1
  // gone: no heartbeat for 3.0 s").
  std::vector<std::string> changes(std::chrono::milliseconds timeout);
  // Heartbeats ignored because of a foreign run id, config digest or schema version.
  long foreign() const;
  std::vector<PeerStatus> peers() const;
  // Mean busy fraction of the actors heard from within `timeout` (0 when none); out-of-range
  // values from a peer count as 0 or 1.
  double actor_busy_fraction(std::chrono::milliseconds timeout) const;

 private:
  std::string run_id_;
  uint64_t digest_;
  mutable std::mutex mu_;
  std::map<std::pair<int, long>, PeerStatus> peers_;
  bool learner_finished_ = false;
  long foreign_ = 0;
};

}  // namespace copo::learner
