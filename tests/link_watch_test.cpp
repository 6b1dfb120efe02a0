// The actor's verdict on whether the learner hears it (actor/link_watch.h).
#include "actor/link_watch.h"

#include <gtest/gtest.h>

namespace copo::actor {
namespace {

using namespace std::chrono_literals;

TEST(LinkWatch, DeafOnlyAfterTheTimeoutWithTheLearnerUpAndUnheard) {
  const auto t0 = LinkWatch::Clock::now();
  LinkWatch w(10.0, t0);
  EXPECT_FALSE(w.deaf(t0 + 9s, true, false));
  EXPECT_TRUE(w.deaf(t0 + 11s, true, false));
  // A moment heard, or the learner down, starts the clock again.
  EXPECT_FALSE(w.deaf(t0 + 12s, true, true));
  EXPECT_FALSE(w.deaf(t0 + 21s, true, false));
  EXPECT_FALSE(w.deaf(t0 + 22s, false, false));
  EXPECT_FALSE(w.deaf(t0 + 31s, true, false));
  EXPECT_TRUE(w.deaf(t0 + 33s, true, false));
}

TEST(LinkWatch, EachReconnectionInARowWaitsTwiceAsLongUntilHeard) {
  const auto t0 = LinkWatch::Clock::now();
  LinkWatch w(1.0, t0);
  auto t = t0;
  for (double expected : {2.0, 4.0, 8.0, 16.0, 16.0}) {
    t += 20s;
    ASSERT_TRUE(w.deaf(t, true, false));
    w.reconnected(t);
    EXPECT_EQ(w.timeout_s(), expected);
  }
  EXPECT_FALSE(w.deaf(t + 15s, true, false));
  EXPECT_TRUE(w.deaf(t + 17s, true, false));
  EXPECT_FALSE(w.deaf(t + 18s, true, true));  // heard: back to the first timeout
  EXPECT_EQ(w.timeout_s(), 1.0);
  EXPECT_TRUE(w.deaf(t + 20s, true, false));
}

TEST(LinkWatch, ZeroTimeoutNeverDeaf) {
  const auto t0 = LinkWatch::Clock::now();
  LinkWatch w(0.0, t0);
  EXPECT_FALSE(w.deaf(t0 + 1000s, true, false));
}

}  // namespace
}  // namespace copo::actor
