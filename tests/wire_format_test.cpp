// Round trips between the learner's batches / networks and the DDS wire types, through the
// real CDR serialisation, and refusal of malformed samples.
#include "actor/wire_format.h"

#include <gtest/gtest.h>

#include <cmath>

#include "idl/copoPubSubTypes.h"
#include "learner/local_trainer.h"
#include "train_test_config.h"

namespace copo::learner {
namespace {

// Serialise and deserialise with the generated type support, as DDS does on the wire.
template <typename T, typename PubSub>
T through_cdr(const T& in) {
  PubSub type;
  T copy = in;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&copy)());
  EXPECT_TRUE(type.serialize(&copy, &payload));
  T out;
  EXPECT_TRUE(type.deserialize(&payload, &out));
  return out;
}

Batch collect(Algorithm algo, LocalTrainer** keep = nullptr) {
  TrainConfig c = test::small_train_config("roundabout", 16, 60);
  c.algorithm = algo;
  static std::vector<std::unique_ptr<LocalTrainer>> trainers;
  trainers.push_back(std::make_unique<LocalTrainer>(c));
  Batch b;
  trainers.back()->collector().collect(trainers.back()->policy(), trainers.back()->lcf(), b);
  if (keep) *keep = trainers.back().get();
  return b;
}

void expect_same_training_data(const Batch& a, const Batch& b) {
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(a.obs, b.obs);
  EXPECT_EQ(a.actions, b.actions);
  EXPECT_EQ(a.logp, b.logp);
  for (int s = 0; s < 3; ++s) EXPECT_EQ(a.rewards[s], b.rewards[s]);
  EXPECT_EQ(a.lcf, b.lcf);
  EXPECT_EQ(a.critic_obs, b.critic_obs);
  EXPECT_EQ(a.bootstrap_obs, b.bootstrap_obs);
  EXPECT_EQ(a.bootstrap_critic_obs, b.bootstrap_critic_obs);
  ASSERT_EQ(a.segments.size(), b.segments.size());
  for (size_t k = 0; k < a.segments.size(); ++k) {
    EXPECT_EQ(a.segments[k].start, b.segments[k].start);
    EXPECT_EQ(a.segments[k].length, b.segments[k].length);
    EXPECT_EQ(a.segments[k].terminated, b.segments[k].terminated);
    EXPECT_EQ(a.segments[k].bootstrap, b.segments[k].bootstrap);
    EXPECT_EQ(a.agent_of[a.segments[k].start], b.agent_of[b.segments[k].start]);
  }
  EXPECT_EQ(a.metrics.ended, b.metrics.ended);
  EXPECT_EQ(a.metrics.reward_sum, b.metrics.reward_sum);
  EXPECT_EQ(a.env_steps, b.env_steps);
}

TEST(WireFormat, FragmentRoundTripThroughCdr) {
  for (Algorithm algo : {Algorithm::kCopo, Algorithm::kMfpo}) {
    const Batch b = collect(algo);
    ASSERT_GT(b.size(), 100);
    const wire::TrajectoryFragment f = to_fragment(b, {"run-1", 3, 17, 5, "roundabout"});
    const wire::TrajectoryFragment g =
        through_cdr<wire::TrajectoryFragment, wire::TrajectoryFragmentPubSubType>(f);
    EXPECT_EQ(g.run_id(), "run-1");
    EXPECT_EQ(g.actor_id(), 3);
    EXPECT_EQ(g.sequence_number(), 17u);
    EXPECT_EQ(g.policy_version(), 5u);
    const Batch back = from_fragment(g);
    expect_same_training_data(b, back);
    // The learner counts the fragment's endings under its actor.
    ASSERT_EQ(back.metrics.ended_by_source.size(), 1u);
    EXPECT_EQ(back.metrics.ended_by_source.begin()->first, 3);
    EXPECT_EQ(back.metrics.ended_by_source.begin()->second, b.metrics.ended);
  }
}

TEST(WireFormat, MalformedFragmentsAreRefusedWithTheField) {
  const Batch b = collect(Algorithm::kCopo);
  const wire::TrajectoryFragment good = to_fragment(b, {"run", 1, 2, 0, "roundabout"});
  auto expect_refused = [&](wire::TrajectoryFragment f, const std::string& what) {
    try {
      from_fragment(f);
      FAIL() << "accepted: " << what;
    } catch (const WireError& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("fragment 2 from actor 1"), std::string::npos)
          << e.what();
    }
  };
  auto f = good;
  f.schema_version(99);
  expect_refused(f, "schema version");
  f = good;
  f.segments()[0].observations().pop_back();
  expect_refused(f, "observations has");
  f = good;
  f.segments()[1].actions()[0] = std::nanf("");
  expect_refused(f, "actions contains NaN");
  f = good;
  f.segments()[0].reward_global().push_back(1.0f);
  expect_refused(f, "reward_global");
  f = good;
  f.segments()[0].lcf(3.0f);
  expect_refused(f, "lcf outside");
  f = good;
  f.obs_dim(0);
  expect_refused(f, "obs_dim");
  f = good;
  f.metrics().agents_ended(good.metrics().agents_ended() + 1);
  expect_refused(f, "metrics.agents_ended");
  f = good;
  f.segments()[0].length(0);
  expect_refused(f, "segment 0: length");
  for (auto& s : f.segments()) s.terminated(!s.terminated());
  f.segments()[0].length(good.segments()[0].length());
  expect_refused(f, "bootstrap");
  // Claimed sizes far beyond the values carried: refused by the size checks, before the batch
  // allocates what the claims would need (here 16 x 100,000 x 65,536 floats, 420 GB, which
  // surfaced as std::bad_alloc or an out-of-memory kill when the checks came after it).
  f = good;
  f.critic_dim(65536);
  for (auto& s : f.segments()) s.length(100000);
  while (f.segments().size() < 16) f.segments().push_back(f.segments()[0]);
  expect_refused(f, "observations has");
  auto& s0 = f.segments()[0];
  s0.observations().resize(size_t(100000) * f.obs_dim());
  s0.actions().resize(200000);
  for (auto* v : {&s0.behaviour_logp(), &s0.reward_individual(), &s0.reward_neighbourhood(),
                  &s0.reward_global()})
    v->resize(100000);
  expect_refused(f, "critic_inputs has");
}

TEST(WireFormat, PolicyUpdateRoundTrip) {
  LocalTrainer* t = nullptr;
  collect(Algorithm::kCopo, &t);
  t->lcf().p = 0.3;
  t->lcf().q = std::log(0.2);
  const wire::PolicyUpdate u =
      to_policy_update(t->policy(), t->lcf(), 42, "run", -1, 16, 0xABCDULL);
  const wire::PolicyUpdate v = through_cdr<wire::PolicyUpdate, wire::PolicyUpdatePubSubType>(u);
  nn::Mlp<float> fresh(t->policy().sizes());
  LcfDistribution lcf;
  apply_policy_update(v, fresh, lcf);
  EXPECT_TRUE(
      std::equal(fresh.params().begin(), fresh.params().end(), t->policy().params().begin()));
  EXPECT_NEAR(lcf.mean(), t->lcf().mean(), 1e-12);
  EXPECT_NEAR(lcf.stddev(), t->lcf().stddev(), 1e-12);
  EXPECT_EQ(v.version(), 42u);
  EXPECT_EQ(v.config_digest(), 0xABCDULL);
  // A network of another shape is refused, and left untouched.
  nn::Mlp<float> other({t->policy().input_size(), 8, 8, 4});
  const std::vector<float> before(other.params().begin(), other.params().end());
  EXPECT_THROW(apply_policy_update(v, other, lcf), WireError);
  EXPECT_TRUE(std::equal(other.params().begin(), other.params().end(), before.begin()));
  wire::PolicyUpdate bad = v;
  bad.policy_weights()[3] = INFINITY;
  EXPECT_THROW(apply_policy_update(bad, fresh, lcf), WireError);
}

TEST(WireFormat, ConfigDigestSeparatesConfigs) {
  TrainConfig a;
  a.scene.scene = "roundabout";
  a.scene = sim::resolve_scene_config(a.scene);
  TrainConfig b = a;
  EXPECT_EQ(config_digest(a), config_digest(b));
  b.lr = 1e-4;
  EXPECT_NE(config_digest(a), config_digest(b));
}

}  // namespace
}  // namespace copo::learner
