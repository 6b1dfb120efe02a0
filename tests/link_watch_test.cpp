// The actor's verdict on whether the learner hears it (actor/link_watch.h).
#include "actor/link_watch.h"

#include <gtest/gtest.h>

namespace copo::actor {
namespace {

using namespace std::chrono_literals;

const auto kHeard = [] { return true; };
const auto kUnheard = [] { return false; };

TEST(LinkWatch, DeafOnlyAfterTheTimeoutWithTheLearnerUpAndUnheard) {
  const auto t0 = LinkWatch::Clock::now();
  LinkWatch w(10.0, t0);
  EXPECT_FALSE(w.deaf(t0 + 9s, true, kUnheard));
  EXPECT_TRUE(w.deaf(t0 + 11s, true, kUnheard));
  // A moment heard, or the learner down, starts the clock again.
  EXPECT_FALSE(w.deaf(t0 + 12s, true, kHeard));
  EXPECT_FALSE(w.deaf(t0 + 21s, true, kUnheard));
  EXPECT_FALSE(w.deaf(t0 + 22s, false, kUnheard));
  EXPECT_FALSE(w.deaf(t0 + 31s, true, kUnheard));
  EXPECT_TRUE(w.deaf(t0 + 33s, true, kUnheard));
}

TEST(LinkWatch, EachReconnectionInARowWaitsTwiceAsLongUntilHeard) {
  const auto t0 = LinkWatch::Clock::now();
  LinkWatch w(1.0, t0);
  auto t = t0;
  for (double expected : {2.0, 4.0, 8.0, 16.0, 16.0}) {
    t += 20s;
    ASSERT_TRUE(w.deaf(t, true, kUnheard));
    w.reconnected(t);
    EXPECT_EQ(w.timeout_s(), expected);
  }
  EXPECT_FALSE(w.deaf(t + 15s, true, kUnheard));
  EXPECT_TRUE(w.deaf(t + 17s, true, kUnheard));
  EXPECT_FALSE(w.deaf(t + 18s, true, kHeard));  // heard: back to the first timeout
  EXPECT_EQ(w.timeout_s(), 1.0);
  EXPECT_TRUE(w.deaf(t + 20s, true, kUnheard));
}

TEST(LinkWatch, ZeroTimeoutNeverDeaf) {
  const auto t0 = LinkWatch::Clock::now();
  LinkWatch w(0.0, t0);
  int asked = 0;
  EXPECT_FALSE(w.deaf(t0 + 1000s, true, [&] { return ++asked, false; }));
  EXPECT_EQ(asked, 0);  // an idle watch never takes the writer's lock
}

TEST(LinkWatch, AsksWhetherHeardOnlyWhileTheLearnerIsUp) {
  const auto t0 = LinkWatch::Clock::now();
  LinkWatch w(10.0, t0);
  int asked = 0;
  auto unheard = [&] { return ++asked, false; };
  EXPECT_FALSE(w.deaf(t0 + 20s, false, unheard));
  EXPECT_EQ(asked, 0);
  EXPECT_FALSE(w.deaf(t0 + 25s, true, unheard));  // the clock started when the learner was down
  EXPECT_TRUE(w.deaf(t0 + 31s, true, unheard));
  EXPECT_EQ(asked, 2);
}

}  // namespace
}  // namespace copo::actor
