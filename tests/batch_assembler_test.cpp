// The distributed learner's intake (learner/batch_assembler.h): a synchronous batch is in actor
// order whatever the arrival order, refusals are counted per actor and by reason, and every
// fragment received is accounted for (trained, rejected, unfinished or drained).
#include "learner/batch_assembler.h"

#include <gtest/gtest.h>

#include "actor/sampler.h"
#include "actor/wire_format.h"
#include "train_test_config.h"

namespace copo::learner {
namespace {

TrainConfig small() {
  TrainConfig c = test::small_train_config("roundabout", 8, 40);
  c.fragment_length = 20;
  return c;
}

struct Fixture {
  TrainConfig c = small();
  uint64_t digest = config_digest(c);
  GateSettings settings(bool synchronous) const {
    GateSettings g;
    g.run_id = "r";
    g.config_digest = digest;
    g.obs_dim = network_inputs(c).obs_dim;
    g.max_policy_lag = synchronous ? 0 : 4;
    g.synchronous = synchronous;
    g.sync_actors = 2;
    g.sync_share = 20;
    return g;
  }
  // A 20-step fragment sampled by actor `actor` (its own seeds), as the actor sends it.
  wire::TrajectoryFragment fragment(int actor, uint64_t sequence, Batch* batch = nullptr,
                                    const std::string& run = "r") const {
    Sampler s(c, actor);
    nn::Mlp<float> policy({s.obs_dim(), c.hidden, c.hidden, 4});
    Rng init(1);
    policy.init_normc(init, 1.0, 0.01);
    Batch b;
    for (uint64_t k = 0; k <= sequence; ++k) s.collect_fragment(policy, LcfDistribution{}, b);
    if (batch) *batch = b;
    return to_fragment(b, {run, actor, sequence, 0, c.scene.scene, digest, 7});
  }
};

TEST(BatchAssembler, SynchronousBatchesAreInActorOrderWhateverTheArrival) {
  Fixture fx;
  Batch b0, b1;
  const auto f0 = fx.fragment(0, 0, &b0), f1 = fx.fragment(1, 0, &b1);
  BatchAssembler late_first(fx.settings(true), 40), in_order(fx.settings(true), 40);
  EXPECT_TRUE(late_first.offer(f1, 0));
  EXPECT_FALSE(late_first.full());
  EXPECT_TRUE(late_first.offer(f0, 0));
  EXPECT_TRUE(in_order.offer(f0, 0));
  EXPECT_TRUE(in_order.offer(f1, 0));
  ASSERT_TRUE(late_first.full() && in_order.full());
  Batch x, y, direct;
  double lag = -1;
  late_first.take(x, &lag);
  in_order.take(y, nullptr);
  const Batch* parts[] = {&b0, &b1};
  concat_batches(parts, direct);
  EXPECT_EQ(x.obs, y.obs);
  EXPECT_EQ(x.obs, direct.obs);
  EXPECT_EQ(x.rewards[kNeighbourhood], direct.rewards[kNeighbourhood]);
  EXPECT_EQ(x.env_steps, 40);
  EXPECT_EQ(lag, 0.0);
  EXPECT_EQ(late_first.trained(), 2);
  EXPECT_EQ(late_first.accounts().at(1).trained, 1);
  // In the next batch, a second fragment of actor 0 is more than its share: refused.
  EXPECT_TRUE(late_first.offer(fx.fragment(0, 1), 0));
  EXPECT_FALSE(late_first.offer(fx.fragment(0, 2), 0));
  EXPECT_EQ(late_first.accounts().at(0).rejected, 1);
}

TEST(BatchAssembler, EveryFragmentReceivedIsAccountedFor) {
  Fixture fx;
  BatchAssembler a(fx.settings(false), 40);
  EXPECT_TRUE(a.offer(fx.fragment(0, 0), 0));
  EXPECT_FALSE(a.offer(fx.fragment(3, 0, nullptr, "another run"), 0));
  EXPECT_EQ(a.accounts().at(3).rejected, 1);
  EXPECT_EQ(a.gate().rejected().size(), 1u);
  EXPECT_EQ(a.abandon(), 1);      // a stop with half a batch
  a.drain(fx.fragment(1, 0), 0);  // queued at the end: passes the gate, not trained on
  a.drain(fx.fragment(1, 0), 0);  // a replay of the same sequence number: refused
  EXPECT_EQ(a.received(), 4);
  EXPECT_EQ(a.trained(), 0);
  EXPECT_EQ(a.unfinished(), 2);
  EXPECT_EQ(a.rejected(), 2);
  EXPECT_TRUE(a.accounting_adds_up());
  bool line = false;
  for (const std::string& l : a.report(0, 0))
    line |=
        l.rfind("fragment accounting: 4 received = 0 trained on + 2 rejected + 2 in an", 0) == 0;
  EXPECT_TRUE(line);
}

TEST(BatchAssembler, MadeUpActorIdsAreNotRememberedWithoutBound) {
  Fixture fx;
  BatchAssembler a(fx.settings(false), 40);
  wire::TrajectoryFragment f = fx.fragment(0, 0, nullptr, "another run");
  for (int id = 0; id < 5000; ++id) {
    f.actor_id(id);
    a.offer(f, 0);
  }
  EXPECT_EQ(a.received(), 5000);
  EXPECT_EQ(a.rejected(), 5000);
  EXPECT_LE(a.accounts().size(), 4096u);
  EXPECT_TRUE(a.accounting_adds_up());
}

// The heartbeat's reject counts (copo_monitor): per actor and reason, alive actors first, then
// the largest counts, at most as many as asked for.
TEST(BatchAssembler, RejectCountsByActorAndReasonAliveActorsFirst) {
  Fixture fx;
  BatchAssembler a(fx.settings(false), 1000);
  wire::TrajectoryFragment foreign = fx.fragment(0, 0, nullptr, "another run");
  for (int k = 0; k < 3; ++k) {
    foreign.actor_id(100);  // a flood from a made-up id
    a.offer(foreign, 0);
  }
  foreign.actor_id(1);
  a.offer(foreign, 0);
  EXPECT_TRUE(a.offer(fx.fragment(1, 0), 0));
  EXPECT_FALSE(a.offer(fx.fragment(1, 0), 0));  // replayed
  const auto all = a.reject_counts(12, {1});
  ASSERT_EQ(all.size(), 3u);
  EXPECT_EQ(all[0].actor_id(), 1);  // alive: first, whatever its counts
  EXPECT_EQ(all[1].actor_id(), 1);
  EXPECT_EQ(all[2].actor_id(), 100);
  EXPECT_EQ(all[2].reason(), "run id");
  EXPECT_EQ(all[2].count(), 3u);
  const auto largest = a.reject_counts(1, {});
  ASSERT_EQ(largest.size(), 1u);
  EXPECT_EQ(largest[0].actor_id(), 100);
}

}  // namespace
}  // namespace copo::learner
