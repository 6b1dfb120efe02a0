// The actors' flow control: production follows the learner's consumption, a dead actor's share
// goes to the others, backlog stops grants, synchronous runs send one fragment per version.
#include "actor/send_credit.h"

#include <gtest/gtest.h>

namespace copo::actor {
namespace {

int send_all(SendCredit& c, int actors) {
  int n = 0;
  while (c.may_send(actors) && n < 1000) {
    c.sent();
    ++n;
  }
  return n;
}

// The first version grants run_ahead shares (the batch to train on and the next one), then each
// version one share: the learner never waits for the sampling of the batch it trains on next.
TEST(SendCredit, ActorsRunOneBatchAheadThenSendTheirShareOfOneBatchPerVersion) {
  SendCredit c(4.0, 2.0);       // batch = 4 fragments
  EXPECT_FALSE(c.may_send(2));  // nothing before the first policy
  c.on_version(0, false, 0, 2);
  EXPECT_EQ(send_all(c, 2), 4);
  for (uint64_t v = 1; v < 5; ++v) {
    c.on_version(v, false, 0, 2);
    EXPECT_EQ(send_all(c, 2), 2) << "version " << v;
  }
}

TEST(SendCredit, SurvivorsTakeOverTheShareOfADeadActor) {
  SendCredit c(4.0, 2.0);
  c.on_version(0, false, 0, 2);
  EXPECT_EQ(send_all(c, 2), 4);
  c.on_version(1, false, 0, 2);
  EXPECT_EQ(send_all(c, 2), 2);
  // The other actor dies before sending: the learner still needs 2 fragments.
  EXPECT_EQ(send_all(c, 1), 2);
}

TEST(SendCredit, UnusedCreditCarriesOverUpToRunAhead) {
  SendCredit c(4.0, 2.0);
  c.on_version(0, false, 0, 1);
  c.on_version(1, false, 0, 1);  // a slow actor sent nothing under version 0
  c.on_version(2, false, 0, 1);
  EXPECT_EQ(send_all(c, 1), 8);  // capped at run_ahead = 2 batches
}

TEST(SendCredit, NoGrantWhileTheLearnerReportsABacklog) {
  SendCredit c(4.0, 2.0);
  c.on_version(0, false, 0, 1);
  EXPECT_EQ(send_all(c, 1), 8);
  c.on_version(1, false, 8, 1);  // 8 fragments queued = 2 batches
  EXPECT_EQ(send_all(c, 1), 0);
  c.on_version(2, false, 2, 1);
  EXPECT_EQ(send_all(c, 1), 4);
}

TEST(SendCredit, SynchronousIsOneFragmentPerVersion) {
  SendCredit c(4.0, 2.0);
  for (uint64_t v = 0; v < 3; ++v) {
    c.on_version(v, true, 0, 4);
    EXPECT_EQ(send_all(c, 4), 1);
  }
}

TEST(SendCredit, StallAddsOneAndAnEarlierVersionRestarts) {
  SendCredit c(4.0, 2.0);
  c.on_version(5, false, 0, 2);
  EXPECT_EQ(send_all(c, 2), 4);
  c.on_stall();
  EXPECT_EQ(send_all(c, 2), 1);
  c.on_version(3, false, 0, 2);  // a learner resumed from an older checkpoint: run ahead again
  EXPECT_EQ(send_all(c, 2), 4);
  SendCredit unbounded(4.0, 0.0);
  unbounded.on_version(0, false, 100, 1);
  EXPECT_EQ(send_all(unbounded, 1), 1000);
}

}  // namespace
}  // namespace copo::actor
