#pragma once
// The learner's check of every incoming fragment, in a fixed order so that each refusal has the
// most specific reason: foreign run or config, malformed (sizes, finite numbers; named by
// from_fragment), observation size, oversized, duplicate or replayed sequence number, policy
// version from the future, stale, and in synchronous runs the actor set. Refusals are counted
// by reason and logged rate-limited (the first of each reason, then at most one line per reason
// every 10 s), so a hostile or broken peer can neither crash the learner nor flood its log.
#include <chrono>
#include <cstdint>
#include <deque>
#include <map>
#include <string>
#include <vector>

#include "actor/rollout.h"
#include "idl/copo.h"

namespace copo::learner {

struct GateSettings {
  std::string run_id;
  uint64_t config_digest = 0;
  int obs_dim = 0;
  int max_policy_lag = 4;
  bool synchronous = false;
  int sync_actors = 1;
  long sync_share = 0;  // env steps each synchronous actor samples per batch (0: one fragment)
  long max_transitions = 200000;  // per fragment (200 steps x 60 agents is 12,000)
  size_t max_senders = 4096;      // (actor, incarnation) pairs remembered for replay checks
};

class FragmentGate {
 public:
  explicit FragmentGate(GateSettings s) : s_(std::move(s)) {}
  // "" when accepted (then *out holds the batch), else the reason. `batch_steps`: env steps
  // each actor already has in the batch being assembled (synchronous runs take each actor's
  // share, in as many fragments as its layout makes, and no more).
  std::string check(const wire::TrajectoryFragment& f, long current_version,
                    const std::map<long, long>& batch_steps, Batch* out);
  // Counts a refusal and logs it rate-limited.
  void reject(const std::string& reason, const wire::TrajectoryFragment& f);
  const std::map<std::string, long>& rejected() const { return rejected_; }
  long total_rejected() const { return total_; }
  const std::string& last_detail() const { return detail_; }
  // Per sender (actor id, incarnation) that reached the sequence check: the last sequence number
  // (replay check), fragments seen and sequence numbers skipped (lost in transit) between them.
  // Bounded: at most max_senders are remembered.
  struct SenderStats {
    uint64_t last = 0;
    long received = 0;
    long gaps = 0;
  };
  const std::map<std::pair<long, uint64_t>, SenderStats>& senders() const { return senders_; }
  long sequence_gaps() const { return gaps_; }

 private:
  GateSettings s_;
  std::map<std::pair<long, uint64_t>, SenderStats> senders_;
  long gaps_ = 0;
  std::deque<std::pair<long, uint64_t>> sender_order_;
  std::map<std::string, long> rejected_;
  std::map<std::string, std::chrono::steady_clock::time_point> last_log_;
  std::map<std::string, long> unlogged_;
  long total_ = 0;
  std::string detail_;
};

}  // namespace copo::learner
