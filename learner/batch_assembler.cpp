#include "learner/batch_assembler.h"

#include <algorithm>
#include <tuple>

#include "common/logging.h"

namespace copo::learner {

BatchAssembler::BatchAssembler(const GateSettings& gate, long batch_steps)
    : gate_(gate), batch_steps_(batch_steps), synchronous_(gate.synchronous) {}

ActorAccount* BatchAssembler::account(long actor) {
  if (accounts_.size() >= 4096 && !accounts_.count(actor)) return nullptr;
  return &accounts_[actor];
}

bool BatchAssembler::offer(const wire::TrajectoryFragment& f, long current) {
  ++received_;
  const long actor = f.actor_id();
  Part p;
  const std::string reason = gate_.check(f, current, steps_by_actor_, &p.batch);
  if (!reason.empty()) {
    gate_.reject(reason, f);
    if (ActorAccount* a = account(actor)) {
      ++a->rejected;
      ++a->rejected_by_reason[reason];
    }
    return false;
  }
  p.actor = actor;
  p.sequence = f.sequence_number();
  steps_by_actor_[actor] += p.batch.env_steps;
  part_steps_ += p.batch.env_steps;
  lag_sum_ += current - static_cast<long>(f.policy_version());
  parts_.push_back(std::move(p));
  return true;
}

void BatchAssembler::take(Batch& out, double* mean_lag) {
  if (synchronous_)
    std::sort(parts_.begin(), parts_.end(), [](const Part& a, const Part& b) {
      return std::tie(a.actor, a.sequence) < std::tie(b.actor, b.sequence);
    });
  std::vector<const Batch*> batches;
  for (const Part& p : parts_) {
    batches.push_back(&p.batch);
    if (ActorAccount* a = account(p.actor); a && ++a->trained == 1)
      // Once per actor: what tests and operators wait for to know an actor's data is in.
      spdlog::info("actor {}: first fragment trained on", p.actor);
  }
  concat_batches(batches, out);
  trained_ += static_cast<long>(parts_.size());
  if (mean_lag) *mean_lag = parts_.empty() ? 0.0 : lag_sum_ / parts_.size();
  parts_.clear();
  steps_by_actor_.clear();
  part_steps_ = 0;
  lag_sum_ = 0;
}

long BatchAssembler::abandon() {
  const long n = static_cast<long>(parts_.size());
  unfinished_ += n;
  parts_.clear();
  steps_by_actor_.clear();
  part_steps_ = 0;
  lag_sum_ = 0;
  return n;
}

void BatchAssembler::drain(const wire::TrajectoryFragment& f, long current) {
  ++received_;
  Batch ignored;
  const std::string reason = gate_.check(f, current, {}, &ignored);
  if (!reason.empty())
    gate_.reject(reason, f);
  else
    ++unfinished_;
}

std::vector<wire::RejectCount> BatchAssembler::reject_counts(size_t max,
                                                             const std::set<long>& first) const {
  std::vector<wire::RejectCount> all;
  for (const auto& [actor, a] : accounts_)
    for (const auto& [reason, n] : a.rejected_by_reason) {
      wire::RejectCount r;
      r.actor_id(static_cast<int32_t>(actor));
      r.reason(reason);
      r.count(static_cast<uint64_t>(n));
      all.push_back(std::move(r));
    }
  auto rank = [&](const wire::RejectCount& r) {
    return std::make_pair(first.count(r.actor_id()) == 0, -static_cast<int64_t>(r.count()));
  };
  std::stable_sort(all.begin(), all.end(),
                   [&](const auto& a, const auto& b) { return rank(a) < rank(b); });
  if (all.size() > max) all.resize(max);
  return all;
}

std::vector<std::string> BatchAssembler::report(long dropped, long still_queued) const {
  std::vector<std::string> lines;
  for (const auto& [k, v] : gate_.rejected())
    lines.push_back(fmt::format("rejected {} fragments: {}", v, k));
  for (const auto& [actor, a] : accounts_)
    lines.push_back(fmt::format("actor {}: {} fragments trained on, {} rejected", actor, a.trained,
                                a.rejected));
  // Every fragment that reached this process, accounted for (tests/churn_test.sh checks it).
  lines.push_back(fmt::format(
      "fragment accounting: {} received = {} trained on + {} rejected + {} in an unfinished "
      "batch or queued at the end; besides, {} dropped (queue full) and {} still queued",
      received_, trained_, rejected(), unfinished_, dropped, still_queued));
  int shown = 0;
  for (const auto& [sender, st] : gate_.senders())
    if (++shown <= 64)
      lines.push_back(
          fmt::format("actor {} incarnation {:016x}: {} fragments received, {} "
                      "sequence gaps",
                      sender.first, sender.second, st.received, st.gaps));
  if (shown > 64) lines.push_back(fmt::format("... and {} more senders", shown - 64));
  lines.push_back(fmt::format("{} sequence gaps in all", gate_.sequence_gaps()));
  return lines;
}

}  // namespace copo::learner
