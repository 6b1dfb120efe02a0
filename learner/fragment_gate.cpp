#include "learner/fragment_gate.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <limits>

#include "actor/wire_format.h"

namespace copo::learner {

std::string FragmentGate::check(const wire::TrajectoryFragment& f, long current_version,
                                const std::map<long, long>& batch_steps, Batch* out) {
  detail_.clear();
  if (f.run_id() != s_.run_id) return "run id";
  if (f.config_digest() != s_.config_digest) return "config digest";
  long transitions = 0;
  for (const auto& seg : f.segments()) transitions += static_cast<long>(seg.length());
  if (transitions > s_.max_transitions || f.segments().size() > size_t(s_.max_transitions)) {
    detail_ = std::to_string(transitions) + " transitions";
    return "oversized";
  }
  try {
    *out = from_fragment(f);
  } catch (const WireError& e) {
    detail_ = e.what();
    return "malformed";
  }
  if (out->obs_dim != s_.obs_dim) {
    detail_ =
        "obs_dim " + std::to_string(out->obs_dim) + ", expected " + std::to_string(s_.obs_dim);
    return "obs_dim";
  }
  // Replays: every (actor, incarnation) sends increasing sequence numbers.
  const std::pair<long, uint64_t> sender{f.actor_id(), f.incarnation()};
  auto it = senders_.find(sender);
  if (it != senders_.end() && f.sequence_number() <= it->second.last) {
    detail_ = "sequence " + std::to_string(f.sequence_number()) + " after " +
              std::to_string(it->second.last);
    return "duplicate or replayed sequence number";
  }
  // Skipped sequence numbers: fragments of this sender that never arrived (the first is 0).
  const uint64_t expected = it == senders_.end() ? 0 : it->second.last + 1;
  // A hostile sequence number can skip up to 2^64: counted saturating, never overflowing.
  const uint64_t skipped_u = f.sequence_number() - expected;
  const long skipped = skipped_u > uint64_t(std::numeric_limits<long>::max())
                           ? std::numeric_limits<long>::max()
                           : static_cast<long>(skipped_u);
  auto saturating_add = [](long& total, long add) {
    total = add > std::numeric_limits<long>::max() - total ? std::numeric_limits<long>::max()
                                                           : total + add;
  };
  if (it == senders_.end()) {
    if (sender_order_.size() >= s_.max_senders) {  // bounded memory under a flood of senders
      senders_.erase(sender_order_.front());
      sender_order_.pop_front();
    }
    sender_order_.push_back(sender);
  }
  SenderStats& st = senders_[sender];
  st.last = f.sequence_number();
  ++st.received;
  saturating_add(st.gaps, skipped);
  saturating_add(gaps_, skipped);
  const long version = static_cast<long>(f.policy_version());
  if (f.policy_version() > static_cast<uint64_t>(current_version))
    return "policy version from the future";
  if (current_version - version > s_.max_policy_lag) return "stale policy";
  if (s_.synchronous) {
    if (f.actor_id() < 0 || f.actor_id() >= s_.sync_actors)
      return "actor outside the synchronous set";
    const auto in = batch_steps.find(f.actor_id());
    if (in != batch_steps.end() &&
        (s_.sync_share <= 0 || in->second + out->env_steps > s_.sync_share))
      return "more than an actor's share of a synchronous batch";
  }
  return "";
}

void FragmentGate::reject(const std::string& reason, const wire::TrajectoryFragment& f) {
  ++rejected_[reason];
  ++total_;
  const auto now = std::chrono::steady_clock::now();
  auto last = last_log_.find(reason);
  if (last != last_log_.end() && now - last->second < std::chrono::seconds(10)) {
    ++unlogged_[reason];
    return;
  }
  const long skipped = unlogged_[reason];
  unlogged_[reason] = 0;
  last_log_[reason] = now;
  spdlog::warn("rejected fragment {} of actor {}: {}{}{}", f.sequence_number(), f.actor_id(),
               reason, detail_.empty() ? "" : " (" + detail_ + ")",
               skipped > 0 ? " [" + std::to_string(skipped) + " more since the last line]" : "");
}

}  // namespace copo::learner
