// Fast DDS on loopback inside one process: fragments stream reliably and in order, a late
// reader gets exactly the latest policy, and another run's partition sees nothing. Each run of
// this test uses its own domain and partition so that concurrent runs never cross-talk.
#include <gtest/gtest.h>
#include <unistd.h>

#include <thread>

#include "common/dds/dds_node.h"
#include "idl/copoPubSubTypes.h"
#include "learner/copo_trainer.h"
#include "learner/wire_format.h"

namespace copo {
namespace {

using namespace std::chrono_literals;
using eprosima::fastdds::dds::TypeSupport;

dds::DdsOptions options(const std::string& run) {
  dds::DdsOptions o;
  o.domain = 60 + static_cast<int>(::getpid() % 40);
  o.partition = run + "-" + std::to_string(::getpid());
  return o;
}

template <typename Reader>
bool wait_matched(const Reader& r, int n) {
  for (int i = 0; i < 100; ++i) {
    if (r.matched() >= n) return true;
    std::this_thread::sleep_for(50ms);
  }
  return false;
}

learner::Batch real_batch() {
  learner::TrainConfig c;
  c.scene.scene = "roundabout";
  c.scene = sim::resolve_scene_config(c.scene);
  c.env_steps_per_batch = 60;
  c.hidden = 16;
  learner::CopoTrainer t(c);
  learner::Batch b;
  t.collector().collect(t.policy(), t.lcf(), b);
  return b;
}

TEST(DdsLoopback, FragmentsArriveReliablyInOrder) {
  const learner::Batch batch = real_batch();
  dds::QueueReader<wire::TrajectoryFragment> inbox(64);  // outlives the participants
  dds::DdsNode learner_node(options("frag"));
  dds::DdsNode actor_node(options("frag"));
  auto* rt =
      learner_node.topic("copo_fragments", TypeSupport(new wire::TrajectoryFragmentPubSubType()));
  learner_node.create_reader(rt, dds::TopicKind::kStream, &inbox);
  auto* wt =
      actor_node.topic("copo_fragments", TypeSupport(new wire::TrajectoryFragmentPubSubType()));
  auto* writer = actor_node.create_writer(wt, dds::TopicKind::kStream);
  ASSERT_TRUE(wait_matched(inbox, 1)) << "no match within 5 s";
  const int count = 6;
  for (int k = 0; k < count; ++k) {
    wire::TrajectoryFragment f =
        learner::to_fragment(batch, {"run", 7, static_cast<uint64_t>(k), 1, "roundabout"});
    ASSERT_TRUE(dds::write_with_retry(writer, &f));
  }
  for (int k = 0; k < count; ++k) {
    auto f = inbox.pop(30s);
    ASSERT_NE(f, nullptr) << "fragment " << k << " did not arrive (" << inbox.matched()
                          << " matched)";
    EXPECT_EQ(f->sequence_number(), static_cast<uint64_t>(k));
    const learner::Batch b = learner::from_fragment(*f);
    EXPECT_EQ(b.obs, batch.obs);
    EXPECT_EQ(b.segments.size(), batch.segments.size());
  }
  EXPECT_EQ(inbox.dropped(), 0);
  EXPECT_GT(batch.size() * batch.obs_dim * 4, 500000);  // a realistic ~1 MB sample
}

TEST(DdsLoopback, LateReaderGetsTheLatestPolicyOnly) {
  dds::DdsNode learner_node(options("policy"));
  auto* t = learner_node.topic("copo_policy", TypeSupport(new wire::PolicyUpdatePubSubType()));
  auto* writer = learner_node.create_writer(t, dds::TopicKind::kLatest);
  nn::Mlp<float> policy({92, 32, 32, 4});
  learner::LcfDistribution lcf;
  for (uint64_t v = 1; v <= 3; ++v) {
    wire::PolicyUpdate u = learner::to_policy_update(policy, lcf, v, "run", -1, 40, 1);
    ASSERT_TRUE(dds::write_with_retry(writer, &u));
  }
  dds::QueueReader<wire::PolicyUpdate> inbox(4);
  dds::DdsNode actor_node(options("policy"));
  auto* rt = actor_node.topic("copo_policy", TypeSupport(new wire::PolicyUpdatePubSubType()));
  actor_node.create_reader(rt, dds::TopicKind::kLatest, &inbox);
  auto u = inbox.pop(10s);
  ASSERT_NE(u, nullptr);
  EXPECT_EQ(u->version(), 3u);
  EXPECT_EQ(inbox.pop(500ms), nullptr);  // and nothing older
  nn::Mlp<float> copy({92, 32, 32, 4});
  learner::apply_policy_update(*u, copy, lcf);
}

TEST(DdsLoopback, OtherRunsPartitionSeesNothing) {
  dds::QueueReader<wire::Heartbeat> inbox(4);
  dds::DdsNode writer_node(options("mine"));
  dds::DdsNode other_node(options("theirs"));
  auto* rt = other_node.topic("copo_heartbeat", TypeSupport(new wire::HeartbeatPubSubType()));
  other_node.create_reader(rt, dds::TopicKind::kStream, &inbox);
  auto* wt = writer_node.topic("copo_heartbeat", TypeSupport(new wire::HeartbeatPubSubType()));
  auto* writer = writer_node.create_writer(wt, dds::TopicKind::kStream);
  wire::Heartbeat h;
  h.schema_version(wire::kSchemaVersion);
  for (int i = 0; i < 5; ++i) {
    writer->write(&h);
    std::this_thread::sleep_for(50ms);
  }
  EXPECT_EQ(inbox.matched(), 0);
  EXPECT_EQ(inbox.pop(300ms), nullptr);
}

}  // namespace
}  // namespace copo
