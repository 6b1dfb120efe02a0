// copo_inject: a hostile or broken peer for the tests. Joins a run's domain and partition as an
// actor and publishes malformed and forged fragments, each variant from its own actor id
// (100 + k), `--copies` times: foreign run id and config digest, wrong schema version,
// inconsistent sizes, NaN / Inf, an LCF out of range, a missing bootstrap, a claimed huge length,
// a really oversized sample, a version from the future, a negative actor id, and a valid fragment
// replayed with the same sequence number. Prints, as JSON, what the learner should count.
// `--probe SECONDS` instead tests what a peer can reach under DDS Security: for that long it
// listens for policies and offers well-formed fragments (and with `--forge-policy` forged
// policies), then prints what matched and what arrived.
// `--deaf-learner SECONDS` instead plays a learner that actors cannot reach: for that long it
// sends learner heartbeats and a valid policy, and reads no fragment (actor/link_watch.h).
#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <thread>

#include "actor/experiment_config.h"
#include "actor/heartbeat.h"
#include "actor/rollout.h"
#include "actor/run_endpoint.h"
#include "actor/wire_format.h"
#include "common/dds/dds_flags.h"
#include "common/dds/topics.h"
#include "common/logging.h"
#include "idl/copoPubSubTypes.h"

int main(int argc, char** argv) {
  using namespace std::chrono_literals;
  CLI::App app{"Publishes malformed and forged fragments into a run (tests)"};
  std::string config_path, run_id;
  int copies = 2, oversize_transitions = 30000;
  double probe_seconds = 0;
  bool forge_policy = false;
  std::string secure_role = "actor";
  copo::dds::DdsFlags dds;
  app.add_option("--config", config_path, "the run's experiment config")->required();
  app.add_option("--run-id", run_id, "the run's id (DDS partition)")->required();
  app.add_option("--copies", copies, "times each variant is sent")->check(CLI::Range(1, 1000));
  app.add_option("--oversize-transitions", oversize_transitions,
                 "transitions of the really oversized fragment");
  app.add_option("--probe", probe_seconds, "probe for this many seconds instead of forging")
      ->check(CLI::Range(0.1, 600.0));
  app.add_flag("--forge-policy", forge_policy, "with --probe: also publish forged policies");
  double deaf_seconds = 0;
  app.add_option("--deaf-learner", deaf_seconds,
                 "play, for this many seconds, a learner that hears no actor instead of forging")
      ->check(CLI::Range(0.1, 600.0));
  app.add_option("--secure-role", secure_role, "the identity used under --secure");
  copo::dds::add_dds_flags(app, dds);
  CLI11_PARSE(app, argc, argv);
  try {
    copo::init_logging("warn");
    copo::dds::DdsOptions o = copo::dds::resolve_dds_flags(dds, secure_role);
    o.partition = run_id;
    copo::learner::TrainConfig c = copo::learner::load_experiment_file(config_path);
    const uint64_t digest = copo::learner::config_digest(c);
    c.env_steps_per_batch = 50;
    c.num_envs = 1;  // one scene, the batch's steps consecutive
    c.fragment_length = 0;
    c.seed += 977;
    copo::learner::RolloutCollector collector(c);
    copo::nn::Mlp<float> policy({collector.obs_dim(), c.hidden, c.hidden, 4});
    copo::Rng rng(3);
    policy.init_normc(rng);
    copo::learner::LcfDistribution lcf;
    copo::learner::Batch b;
    collector.collect(policy, lcf, b);

    if (deaf_seconds > 0) {
      // Heartbeats as the learner, the policy every 0.2 s, and no fragment reader.
      copo::learner::RunEndpoint ep(o, run_id, digest, copo::wire::LEARNER, 0, 0xDEAFULL);
      ep.heartbeat().set_policy_version(1);
      auto* policy_writer =
          ep.node().create_writer(ep.policy_topic(), copo::dds::TopicKind::kLatest);
      copo::wire::PolicyUpdate u =
          copo::learner::to_policy_update(policy, lcf, 1, run_id, -1, c.scene.num_agents, digest);
      long written = 0;
      const auto end = std::chrono::steady_clock::now() +
                       std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                           std::chrono::duration<double>(deaf_seconds));
      while (std::chrono::steady_clock::now() < end) {
        if (policy_writer->write(&u)) ++written;
        std::this_thread::sleep_for(200ms);
      }
      std::printf("{\"policies_written\": %ld}\n", written);
      return 0;
    }
    copo::dds::QueueReader<copo::wire::PolicyUpdate> policies(4);
    copo::dds::DdsNode node(o);
    using eprosima::fastdds::dds::TypeSupport;
    node.create_reader(
        node.topic(copo::dds::kPolicyTopic, TypeSupport(new copo::wire::PolicyUpdatePubSubType())),
        copo::dds::TopicKind::kLatest, &policies);
    auto* writer =
        node.create_writer(node.topic(copo::dds::kFragmentTopic,
                                      TypeSupport(new copo::wire::TrajectoryFragmentPubSubType())),
                           copo::dds::TopicKind::kStream);
    if (probe_seconds > 0) {
      // What this peer can reach: policies read, fragment and policy readers matched.
      eprosima::fastdds::dds::DataWriter* forger = nullptr;
      std::string forger_state = "not tried";
      if (forge_policy) {
        try {
          forger =
              node.create_writer(node.topic(copo::dds::kPolicyTopic,
                                            TypeSupport(new copo::wire::PolicyUpdatePubSubType())),
                                 copo::dds::TopicKind::kLatest);
          forger_state = "created";
        } catch (const copo::dds::DdsError&) {
          forger_state = "refused";
        }
      }
      copo::wire::TrajectoryFragment f =
          copo::learner::to_fragment(b, {run_id, 77, 0, 0, c.scene.scene, digest, 0xFEEDULL});
      copo::wire::PolicyUpdate forged = copo::learner::to_policy_update(
          policy, lcf, 999999, run_id, -1, c.scene.num_agents, digest);
      long received = 0, written = 0;
      int fragment_readers = 0, policy_readers = 0;
      const auto end = std::chrono::steady_clock::now() +
                       std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                           std::chrono::duration<double>(probe_seconds));
      uint64_t seq = 0;
      while (std::chrono::steady_clock::now() < end) {
        while (policies.pop(0ms)) ++received;
        eprosima::fastdds::dds::PublicationMatchedStatus st;
        writer->get_publication_matched_status(st);
        fragment_readers = std::max(fragment_readers, st.current_count);
        f.sequence_number(seq++);
        if (st.current_count > 0 && writer->write(&f)) ++written;
        if (forger) {
          forger->get_publication_matched_status(st);
          policy_readers = std::max(policy_readers, st.current_count);
          forger->write(&forged);
        }
        std::this_thread::sleep_for(200ms);
      }
      std::printf(
          "{\"policies_received\": %ld, \"fragment_readers_matched\": %d, "
          "\"fragments_written\": %ld, \"policy_writer\": \"%s\", "
          "\"policy_readers_matched\": %d}\n",
          received, fragment_readers, written, forger_state.c_str(), policy_readers);
      return 0;
    }
    auto u = policies.pop(60s);  // the learner's current version makes the forgeries plausible
    if (!u) throw std::runtime_error("no policy from a learner of run " + run_id + " in 60 s");
    const uint64_t version = u->version();
    // The learner's policy reaching us does not mean our fragment writer has matched its reader
    // yet (discovery matches each pair of endpoints on its own): until it has, samples written
    // go to nobody, and the first reasons would be missing from the learner's counts.
    for (const auto give_up = std::chrono::steady_clock::now() + 30s;;) {
      eprosima::fastdds::dds::PublicationMatchedStatus st;
      writer->get_publication_matched_status(st);
      if (st.current_count > 0) break;
      if (std::chrono::steady_clock::now() > give_up)
        throw std::runtime_error("the learner's fragment reader did not match in 30 s");
      std::this_thread::sleep_for(20ms);
    }

    std::map<std::string, long> expected;
    int next_id = 100;
    long sent = 0;
    auto base = [&](uint64_t seq) {
      return copo::learner::to_fragment(
          b, {run_id, next_id, seq, version, c.scene.scene, digest, 0xBADC0FFEEULL + next_id});
    };
    auto send = [&](const std::string& reason, auto mutate, bool same_sequence = false) {
      for (int k = 0; k < copies; ++k) {
        copo::wire::TrajectoryFragment f = base(same_sequence ? 7 : k);
        mutate(f);
        if (!copo::dds::write_blocking(writer, &f, [&] { return true; }))
          throw std::runtime_error("cannot write");
        ++sent;
      }
      if (!reason.empty()) expected[reason] += copies;
      ++next_id;
    };
    using F = copo::wire::TrajectoryFragment;
    const float nan = std::numeric_limits<float>::quiet_NaN();
    const float inf = std::numeric_limits<float>::infinity();
    send("run id", [&](F& f) { f.run_id("someone-else"); });
    send("config digest", [&](F& f) { f.config_digest(f.config_digest() + 1); });
    send("malformed", [&](F& f) { f.schema_version(99); });
    send("malformed", [&](F& f) { f.segments()[0].observations().pop_back(); });
    send("malformed", [&](F& f) { f.segments()[0].actions().push_back(0.5f); });
    send("malformed", [&](F& f) { f.segments()[0].observations()[3] = nan; });
    send("malformed", [&](F& f) { f.segments()[0].reward_individual()[0] = inf; });
    send("malformed", [&](F& f) { f.segments()[0].lcf(7.0f); });
    send("malformed", [&](F& f) {
      for (auto& s : f.segments())
        if (!s.terminated()) s.bootstrap_observation().clear();
    });
    send("malformed", [&](F& f) { f.obs_dim(0); });
    send("oversized", [&](F& f) { f.segments()[0].length(4000000000u); });
    send("oversized", [&](F& f) {
      // A consistent but huge segment: far more transitions than any real fragment.
      auto& s = f.segments()[0];
      const size_t d = f.obs_dim();
      s.length(oversize_transitions);
      s.observations().assign(d * oversize_transitions, 0.1f);
      s.actions().assign(2 * oversize_transitions, 0.0f);
      for (auto* v : {&s.behaviour_logp(), &s.reward_individual(), &s.reward_neighbourhood(),
                      &s.reward_global()})
        v->assign(oversize_transitions, 0.0f);
    });
    send("policy version from the future", [&](F& f) { f.policy_version(version + 1000); });
    // A well-formed fragment replayed: the first copy is judged on its merits (in a synchronous
    // run: not one of the run's actors), every later copy is a replay.
    const int replay_id = next_id;
    send(
        "", [](F&) {}, true);
    expected["duplicate or replayed sequence number"] += copies - 1;
    next_id = -5;  // a negative actor id with valid data
    send("", [](F&) {});
    std::this_thread::sleep_for(200ms);
    writer->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(30, 0));
    std::printf("{\"sent\": %ld, \"version\": %lu, \"replay_actor\": %d, \"expected\": {", sent,
                static_cast<unsigned long>(version), replay_id);
    bool first = true;
    for (const auto& [k, v] : expected) {
      std::printf("%s\"%s\": %ld", first ? "" : ", ", k.c_str(), v);
      first = false;
    }
    std::printf("}}\n");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "copo_inject: error: %s\n", e.what());
    return 2;
  }
  return 0;
}
