// Fast DDS on loopback inside one process: fragments stream reliably and in order, a late
// reader gets exactly the latest policy, and another run's partition sees nothing. Each run of
// this test uses its own domain and partition so that concurrent runs never cross-talk.
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <thread>

#include "actor/heartbeat.h"
#include "actor/wire_format.h"
#include "common/dds/dds_node.h"
#include "idl/copoPubSubTypes.h"
#include "learner/local_trainer.h"
#include "train_test_config.h"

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

// The writer's side of the match. A VOLATILE stream writer sends nothing to a reader it has not
// matched yet, and the two sides match independently: the reader's match alone is not enough
// before the first write (a sample written in between never arrives).
bool wait_writer_matched(eprosima::fastdds::dds::DataWriter* writer, int n) {
  for (int i = 0; i < 100; ++i) {
    eprosima::fastdds::dds::PublicationMatchedStatus st;
    writer->get_publication_matched_status(st);
    if (st.current_count >= n) return true;
    std::this_thread::sleep_for(50ms);
  }
  return false;
}

learner::Batch real_batch() {
  const learner::TrainConfig c = learner::test::small_train_config("roundabout", -1, 60);
  learner::LocalTrainer t(c);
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
  ASSERT_TRUE(wait_writer_matched(writer, 1)) << "the writer did not match within 5 s";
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

// A queue far smaller than the stream: every sample is either delivered, in order, or counted as
// dropped; the stream never stalls and the writer never blocks for good. (Leaving samples in the
// DDS reader for back-pressure stalled this stream for good with Fast DDS 2.9.1, and taking on
// the caller's thread deadlocked against the listener.)
TEST(DdsLoopback, FullQueueDropsCountedAndNeverStalls) {
  dds::QueueReader<wire::Heartbeat> inbox(4);
  dds::DdsNode reader_node(options("full"));
  dds::DdsNode writer_node(options("full"));
  reader_node.create_reader(
      reader_node.topic("copo_heartbeat", TypeSupport(new wire::HeartbeatPubSubType())),
      dds::TopicKind::kStream, &inbox);
  auto* writer = writer_node.create_writer(
      writer_node.topic("copo_heartbeat", TypeSupport(new wire::HeartbeatPubSubType())),
      dds::TopicKind::kStream);
  ASSERT_TRUE(wait_matched(inbox, 1));
  ASSERT_TRUE(wait_writer_matched(writer, 1));
  const int count = 3000;
  std::atomic<bool> produced{false};
  std::thread producer([&] {
    for (int k = 0; k < count; ++k) {
      wire::Heartbeat h;
      h.policy_version(k);
      dds::write_blocking(writer, &h, [] { return true; });
    }
    produced = true;
  });
  long got = 0;
  int64_t last = -1;
  while (got + inbox.dropped() < count) {
    auto h = inbox.pop(10s);
    if (!h) break;
    EXPECT_GT(static_cast<int64_t>(h->policy_version()), last);
    last = static_cast<int64_t>(h->policy_version());
    ++got;
    if (got % 8 == 0) std::this_thread::sleep_for(1ms);  // a consumer slower than the stream
  }
  EXPECT_EQ(got + inbox.dropped(), count)
      << "stalled: " << got << " delivered, " << inbox.dropped() << " dropped";
  if (got + inbox.dropped() < count) std::_Exit(1);  // a stalled writer cannot be torn down
  producer.join();
  EXPECT_TRUE(produced);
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

// deploy/dds/copo_profiles.xml describes the transports the code builds.
TEST(DdsProfile, XmlProfileMatchesTheCodesTransports) {
  auto* factory = eprosima::fastdds::dds::DomainParticipantFactory::get_instance();
  ASSERT_EQ(factory->load_XML_profiles_file(COPO_SOURCE_DIR "/deploy/dds/copo_profiles.xml"),
            ReturnCode_t::RETCODE_OK);
  eprosima::fastdds::dds::DomainParticipantQos q;
  ASSERT_EQ(factory->get_participant_qos_from_profile("copo_participant", q),
            ReturnCode_t::RETCODE_OK);
  EXPECT_FALSE(q.transport().use_builtin_transports);
  ASSERT_EQ(q.transport().user_transports.size(), 2u);
  int shm = 0, udp = 0;
  for (const auto& t : q.transport().user_transports) {
    if (auto* s = dynamic_cast<eprosima::fastdds::rtps::SharedMemTransportDescriptor*>(t.get())) {
      EXPECT_EQ(s->segment_size(), 64u * 1024 * 1024);
      ++shm;
    }
    if (auto* u = dynamic_cast<eprosima::fastdds::rtps::UDPv4TransportDescriptor*>(t.get())) {
      EXPECT_EQ(u->sendBufferSize, 4u * 1024 * 1024);
      EXPECT_EQ(u->receiveBufferSize, 4u * 1024 * 1024);
      EXPECT_EQ(u->maxInitialPeersRange, 16u);
      ++udp;
    }
  }
  EXPECT_EQ(shm, 1);
  EXPECT_EQ(udp, 1);
}

// A policy written on `writer_node` arrives at `inbox`, read on `reader_node`.
void expect_policy_delivered(dds::DdsNode& writer_node, dds::DdsNode& reader_node,
                             dds::QueueReader<wire::PolicyUpdate>& inbox, uint64_t version) {
  reader_node.create_reader(
      reader_node.topic("copo_policy", TypeSupport(new wire::PolicyUpdatePubSubType())),
      dds::TopicKind::kLatest, &inbox);
  auto* w = writer_node.create_writer(
      writer_node.topic("copo_policy", TypeSupport(new wire::PolicyUpdatePubSubType())),
      dds::TopicKind::kLatest);
  wire::PolicyUpdate u;
  u.version(version);
  ASSERT_TRUE(dds::write_with_retry(w, &u));
  auto got = inbox.pop(10s);
  ASSERT_NE(got, nullptr);
  EXPECT_EQ(got->version(), version);
}

// A participant configured from the XML profile talks to one configured in code.
TEST(DdsProfile, ProfileNodeTalksToCodeNode) {
  dds::QueueReader<wire::PolicyUpdate> inbox(4);
  dds::DdsOptions from_xml = options("xml");
  from_xml.profile_file = COPO_SOURCE_DIR "/deploy/dds/copo_profiles.xml";
  dds::DdsNode reader_node(from_xml);
  dds::DdsNode writer_node(options("xml"));
  expect_policy_delivered(writer_node, reader_node, inbox, 7);
}

TEST(DdsOptions, BadEndpointsAndProfilesAreRefusedByName) {
  std::string ip;
  int port = 0;
  dds::parse_ipv4_endpoint("10.0.0.1:11811", "--discovery-server", &ip, &port);
  EXPECT_EQ(ip, "10.0.0.1");
  EXPECT_EQ(port, 11811);
  dds::parse_ipv4_endpoint("192.168.1.20", "--peers", &ip, &port);
  EXPECT_EQ(port, 0);
  for (const char* bad : {"10.0.0", "10.0.0.256", "a.b.c.d", "10.0.0.1:0", "10.0.0.1:70000",
                          "10.0.0.1:", "", "10.0.0.1.5"}) {
    try {
      dds::parse_ipv4_endpoint(bad, "--peers", &ip, &port);
      ADD_FAILURE() << "accepted '" << bad << "'";
    } catch (const dds::DdsError& e) {
      EXPECT_NE(std::string(e.what()).find("--peers"), std::string::npos) << e.what();
    }
  }
  dds::DdsOptions o = options("bad");
  o.profile_file = "/nonexistent/profiles.xml";
  try {
    dds::DdsNode n(o);
    ADD_FAILURE() << "a missing profile file was accepted";
  } catch (const dds::DdsError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/profiles.xml"), std::string::npos);
  }
}

// A participant never takes the ports a killed process left behind (their /dev/shm files), so
// that peers' stale handles to them cannot swallow what is sent to a restarted process.
TEST(DdsParticipantIds, PortsLeftByKilledProcessesAreSkipped) {
  char dir[] = "/tmp/copo_shm_XXXXXX";
  ASSERT_NE(::mkdtemp(dir), nullptr);
  const std::string prefix = std::string(dir) + "/fastrtps_";
  auto touch = [&](int port) {
    FILE* f = std::fopen((prefix + "port" + std::to_string(port)).c_str(), "w");
    ASSERT_NE(f, nullptr);
    std::fclose(f);
  };
  const int domain = 7, base = 7400 + 250 * domain;
  EXPECT_EQ(dds::first_unused_participant_id(domain, 64, prefix), 0);
  touch(base + 10);  // id 0: metatraffic port left
  touch(base + 13);  // id 1: user port left
  EXPECT_EQ(dds::first_unused_participant_id(domain, 64, prefix), 2);
  EXPECT_EQ(dds::first_unused_participant_id(domain + 1, 64, prefix), 0);  // other domain
  EXPECT_EQ(dds::first_unused_participant_id(domain, 2, prefix), -1);
  std::system(("rm -rf " + std::string(dir)).c_str());

  // Real nodes: a leftover of id 0 on this domain is skipped, a live node's ports too, and the
  // nodes still talk.
  dds::DdsOptions o = options("ids");
  const int first = dds::first_unused_participant_id(o.domain);
  ASSERT_GE(first, 0);
  const std::string leftover =
      "/dev/shm/fastrtps_port" + std::to_string(7400 + 250 * o.domain + 10 + 2 * first);
  FILE* f = std::fopen(leftover.c_str(), "w");
  ASSERT_NE(f, nullptr);
  std::fclose(f);
  {
    dds::QueueReader<wire::PolicyUpdate> inbox(4);
    dds::DdsNode a(o), b(o);
    EXPECT_GT(a.participant_id(), first);
    EXPECT_GT(b.participant_id(), a.participant_id());
    expect_policy_delivered(a, b, inbox, 3);
  }
  std::remove(leftover.c_str());
}

// Heartbeats: the monitor counts live peers of the run, ignores other runs' and configs', notices
// silence, and sees the learner's end-of-run announcement.
TEST(Heartbeats, MonitorTracksPeersAndIgnoresOtherRuns) {
  learner::PeerMonitor monitor("run-a", 42);
  dds::DdsNode node(options("hb"));
  auto* topic = node.topic("copo_heartbeat", TypeSupport(new wire::HeartbeatPubSubType()));
  node.create_reader(topic, dds::TopicKind::kStatus, &monitor);
  auto* writer = node.create_writer(topic, dds::TopicKind::kStatus);
  wire::Heartbeat actor;
  actor.run_id("run-a");
  actor.role(wire::ACTOR);
  actor.id(3);
  actor.config_digest(42);
  actor.incarnation(0x1234);
  wire::Heartbeat stranger = actor;
  stranger.run_id("run-b");
  stranger.id(4);
  wire::Heartbeat other_config = actor;
  other_config.config_digest(43);
  other_config.id(5);
  {
    learner::HeartbeatPublisher a(writer, actor, 50ms);
    learner::HeartbeatPublisher b(writer, stranger, 50ms);
    learner::HeartbeatPublisher c(writer, other_config, 50ms);
    for (int i = 0; i < 100 && monitor.alive(wire::ACTOR, 1s) < 1; ++i)
      std::this_thread::sleep_for(20ms);
    EXPECT_EQ(monitor.alive(wire::ACTOR, 1s), 1);
    const auto up = monitor.changes(1s);
    ASSERT_EQ(up.size(), 1u);
    EXPECT_EQ(up[0], "actor 3 up");
    // Schema 4: the publisher fills the host name and pid; the incarnation is the caller's.
    const auto heard = monitor.peers();
    ASSERT_EQ(heard.size(), 1u);
    EXPECT_EQ(heard[0].last.host(), learner::host_name());
    EXPECT_EQ(heard[0].last.pid(), static_cast<uint32_t>(::getpid()));
    EXPECT_EQ(heard[0].last.incarnation(), 0x1234u);
    EXPECT_FALSE(monitor.learner_finished());
    // The other run's and other config's heartbeats may come after this actor's: wait for them.
    for (int i = 0; i < 100 && monitor.foreign() == 0; ++i) std::this_thread::sleep_for(20ms);
  }
  EXPECT_GT(monitor.foreign(), 0);
  // A heartbeat of the previous schema version is foreign too (never a peer).
  const long foreign_before = monitor.foreign();
  wire::Heartbeat old_schema = actor;
  old_schema.schema_version(wire::kSchemaVersion - 1);
  old_schema.id(6);
  for (int i = 0; i < 100 && monitor.foreign() == foreign_before; ++i) {
    writer->write(&old_schema);
    std::this_thread::sleep_for(20ms);
  }
  EXPECT_GT(monitor.foreign(), foreign_before);
  EXPECT_EQ(monitor.peers().size(), 1u);
  // Silence: after the publishers stop, the actor goes.
  for (int i = 0; i < 100 && monitor.alive(wire::ACTOR, 200ms) > 0; ++i)
    std::this_thread::sleep_for(20ms);
  EXPECT_EQ(monitor.alive(wire::ACTOR, 200ms), 0);
  const auto gone = monitor.changes(200ms);
  ASSERT_EQ(gone.size(), 1u);
  EXPECT_EQ(gone[0].rfind("actor 3 gone", 0), 0u) << gone[0];
  wire::Heartbeat learner_hb = actor;
  learner_hb.role(wire::LEARNER);
  learner_hb.id(0);
  learner::HeartbeatPublisher l(writer, learner_hb, 50ms);
  l.finish();
  for (int i = 0; i < 100 && !monitor.learner_finished(); ++i) std::this_thread::sleep_for(20ms);
  EXPECT_TRUE(monitor.learner_finished());
}

}  // namespace
}  // namespace copo
