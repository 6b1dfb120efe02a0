#pragma once
// Whether the learner still hears this actor. An actor can be cut off while the learner's
// heartbeats and policies keep reaching it: Fast DDS 2.9.1's shared-memory transport regenerates
// the ports of a process killed with -9 about a second after the kill, and a participant that
// joined during that regeneration was never heard again (CI, churn test: a restarted actor's
// fragments stayed unacknowledged until it stopped, while it kept the learner "up"). The watch
// says the link is deaf when, for `timeout`, the learner has been up and yet either no learner
// reader was matched to this actor's fragment writer or some fragment stayed unacknowledged; a
// healthy learner acknowledges within milliseconds. The actor then rebuilds its participant as
// a new incarnation. Each deaf verdict in a row doubles the timeout (up to 16 times), so that a
// learner that is up but never acknowledges costs a reconnection now and then, not a storm; a
// heard link resets it.
#include <algorithm>
#include <chrono>

namespace copo::actor {

class LinkWatch {
 public:
  using Clock = std::chrono::steady_clock;
  // timeout_s <= 0: never deaf.
  explicit LinkWatch(double timeout_s, Clock::time_point now = Clock::now())
      : base_(timeout_s), timeout_(timeout_s), since_(now) {}

  // learner_up: its heartbeats arrive; heard(): a learner reader is matched and every fragment
  // written so far is acknowledged. heard is asked only while the watch is on and the learner up,
  // since asking takes the writer's lock. Returns whether the link has been deaf for the timeout.
  template <class Heard>
  bool deaf(Clock::time_point now, bool learner_up, Heard&& heard) {
    if (base_ <= 0) return false;
    const bool is_heard = learner_up && heard();
    if (!learner_up || is_heard) {
      if (is_heard) timeout_ = base_;
      since_ = now;
      return false;
    }
    return now - since_ > std::chrono::duration<double>(timeout_);
  }

  // After a reconnection: the clock starts again, with a longer timeout.
  void reconnected(Clock::time_point now) {
    since_ = now;
    timeout_ = std::min(timeout_ * 2, base_ * 16);
  }

  double timeout_s() const { return timeout_; }

 private:
  double base_, timeout_;
  Clock::time_point since_;
};

}  // namespace copo::actor
