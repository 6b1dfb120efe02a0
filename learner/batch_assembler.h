#pragma once
// The distributed learner's intake: received fragments pass the gate (learner/fragment_gate.h)
// and gather into one train batch of `batch_steps` env steps; a synchronous batch is put in a
// fixed order (by actor, then sequence number) so that it does not depend on arrival times.
// Every fragment received is accounted for: trained on, rejected (by reason and by actor), or
// left in an unfinished batch or drained at the end.
#include <map>
#include <set>
#include <string>
#include <vector>

#include "actor/rollout.h"
#include "idl/copo.h"
#include "learner/fragment_gate.h"

namespace copo::learner {

struct ActorAccount {
  long trained = 0, rejected = 0;
  std::map<std::string, long> rejected_by_reason;
};

class BatchAssembler {
 public:
  BatchAssembler(const GateSettings& gate, long batch_steps);

  // One received fragment, for a batch of policy version `current`. False when the gate refused
  // it (counted).
  bool offer(const wire::TrajectoryFragment& f, long current);
  bool full() const { return part_steps_ >= batch_steps_; }
  // The batch (its parts counted as trained on) and its fragments' mean policy lag; starts the
  // next batch.
  void take(Batch& out, double* mean_lag);
  // A stop before the batch was full: its parts count as unfinished. Returns how many.
  long abandon();
  // A fragment left in the queue at the end: through the gate for the accounting, not trained.
  void drain(const wire::TrajectoryFragment& f, long current);

  long received() const { return received_; }
  long trained() const { return trained_; }
  long unfinished() const { return unfinished_; }
  long rejected() const { return gate_.total_rejected(); }
  bool accounting_adds_up() const { return received_ == trained_ + rejected() + unfinished_; }
  const FragmentGate& gate() const { return gate_; }
  // Per actor id; bounded: a flood of made-up ids is not remembered past 4096.
  const std::map<long, ActorAccount>& accounts() const { return accounts_; }
  // At most `max` (actor, reason) reject counts for the heartbeat: actors in `first` (those
  // alive) before the others, then the largest counts first.
  std::vector<wire::RejectCount> reject_counts(size_t max, const std::set<long>& first) const;
  // The end-of-run report: rejects by reason, per actor, per sender, the accounting line.
  std::vector<std::string> report(long dropped, long still_queued) const;

 private:
  struct Part {
    long actor = 0;
    uint64_t sequence = 0;
    Batch batch;
  };
  ActorAccount* account(long actor);

  FragmentGate gate_;
  long batch_steps_;
  bool synchronous_;
  std::vector<Part> parts_;
  std::map<long, long> steps_by_actor_;  // env steps per actor in this batch
  long part_steps_ = 0;
  double lag_sum_ = 0;
  std::map<long, ActorAccount> accounts_;
  long received_ = 0, trained_ = 0, unfinished_ = 0;
};

}  // namespace copo::learner
