#pragma once
// How many fragments an actor may send before the learner publishes its next policy version.
// Each version means the learner consumed a batch, so it grants this actor its share of one
// batch, by the actors alive now (recomputed at every check: when an actor dies mid-version the
// others take over its share); unused credit carries over up to `run_ahead` shares; no grant
// while the learner reports a backlog of `run_ahead` batches or more. The first version (and a
// restarted learner's) grants the whole `run_ahead`: actors stay run_ahead - 1 batches ahead, so
// the next batch is sampled while the learner trains on this one instead of after it. Production
// follows consumption: the policy lag stays bounded, fast actors idle and leave the CPU to the
// learner, slow ones keep sampling. Synchronous runs: exactly the actor's share of fragments per
// version.
#include <algorithm>
#include <cstdint>

namespace copo::actor {

class SendCredit {
 public:
  // batch_fragments: fragments per train batch (env_steps_per_batch / fragment length);
  // run_ahead <= 0: no bound.
  SendCredit(double batch_fragments, double run_ahead)
      : batch_fragments_(batch_fragments), run_ahead_(run_ahead) {}

  // sync_fragments: synchronous runs, the fragments this actor samples per version.
  void on_version(uint64_t version, bool synchronous, uint32_t learner_backlog, int actors_alive,
                  int sync_fragments = 1) {
    const double left = std::max(0.0, available(actors_alive));
    synchronous_ = synchronous;
    sync_fragments_ = sync_fragments;
    sent_ = 0;
    if (!seen_ || version < version_) {  // the first version, or a learner resumed from earlier
      carry_ = run_ahead_ > 0 ? std::max(0.0, run_ahead_ - 1.0) * share(actors_alive) : 0.0;
      grant_ = true;
    } else {
      grant_ = learner_backlog < run_ahead_ * batch_fragments_;
      carry_ = std::min(std::max(0.0, run_ahead_ - 1.0) * share(actors_alive), left);
    }
    seen_ = true;
    version_ = version;
  }
  bool may_send(int actors_alive) const { return seen_ && available(actors_alive) > 1e-9; }
  void sent() { ++sent_; }
  // No new version for long although the learner is up (fragments of its batch were lost, e.g.
  // while it restarted): one more fragment.
  void on_stall() { carry_ += 1.0; }
  double available(int actors_alive) const {
    if (synchronous_) return static_cast<double>(sync_fragments_ - sent_);
    if (run_ahead_ <= 0) return 1e18;
    return (grant_ ? share(actors_alive) : 0.0) + carry_ - sent_;
  }

 private:
  double share(int actors) const { return batch_fragments_ / std::max(1, actors); }

  double batch_fragments_, run_ahead_;
  bool seen_ = false, synchronous_ = false, grant_ = true;
  uint64_t version_ = 0;
  double carry_ = 0;
  long sent_ = 0;
  int sync_fragments_ = 1;
};

}  // namespace copo::actor
