// copo_actor: steps scenes with the latest policy it received over Fast DDS and publishes
// trajectory fragments of `--fragment-length` env steps; keeps sampling while the learner trains
// (behaviour log-probs travel with the data). Stops on SIGINT / SIGTERM, or when the learner has
// been gone for --learner-timeout seconds.
#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>

#include "common/dds/dds_node.h"
#include "common/dds/topics.h"
#include "common/logging.h"
#include "common/stop_signal.h"
#include "idl/copoPubSubTypes.h"
#include "learner/experiment_config.h"
#include "learner/rollout.h"
#include "learner/wire_format.h"

int main(int argc, char** argv) {
  using namespace std::chrono_literals;
  CLI::App app{"Simulator actor: samples fragments for copo_learner"};
  std::string config_path, run_id = "run", log_level;
  int actor_id = 0, domain = 0, fragment_length = 200, learner_timeout = 30;
  app.add_option("--config", config_path, "experiment config (the learner's)")->required();
  app.add_option("--actor-id", actor_id, "this actor's id (also offsets its seeds)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--run-id", run_id, "DDS partition of the run");
  app.add_option("--domain", domain, "DDS domain (0..101)")->check(CLI::Range(0, 101));
  app.add_option("--fragment-length", fragment_length, "env steps per fragment")
      ->check(CLI::PositiveNumber);
  app.add_option("--learner-timeout", learner_timeout, "seconds without a learner before exiting");
  app.add_option("--log-level", log_level, "log level");
  CLI11_PARSE(app, argc, argv);
  try {
    copo::init_logging(log_level);
    copo::learner::TrainConfig c = copo::learner::load_experiment_file(config_path);
    const uint64_t digest =
        copo::learner::config_digest(c);  // of the config as the learner reads it
    c.seed = c.seed * 1000003ULL + 7919ULL * (actor_id + 1);  // independent sampling per actor
    c.env_steps_per_batch = fragment_length;
    copo::learner::RolloutCollector collector(c);
    copo::nn::Mlp<float> policy({collector.obs_dim(), c.hidden, c.hidden, 4});
    copo::learner::LcfDistribution lcf;
    Eigen::setNbThreads(1);  // inference on one thread, without allocation

    copo::dds::DdsOptions o;
    o.domain = domain;
    o.partition = run_id;
    // The listener outlives the participant (see copo_learner).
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
    copo::install_stop_handlers();
    spdlog::info("actor {} of run {} on domain {}: waiting for the first policy", actor_id, run_id,
                 domain);
    uint64_t version = 0;
    bool have_policy = false;
    auto last_learner = std::chrono::steady_clock::now();
    uint64_t sequence = 0;
    while (!copo::stop_requested()) {
      // Take the newest policy that has arrived.
      for (auto u = policies.pop(have_policy ? 0ms : 500ms); u; u = policies.pop(0ms)) {
        copo::learner::apply_policy_update(*u, policy, lcf);
        version = u->version();
        have_policy = true;
      }
      if (policies.matched() > 0) last_learner = std::chrono::steady_clock::now();
      if (std::chrono::steady_clock::now() - last_learner > std::chrono::seconds(learner_timeout)) {
        spdlog::info("actor {}: no learner for {} s, stopping", actor_id, learner_timeout);
        break;
      }
      if (!have_policy || policies.matched() == 0) continue;
      copo::learner::Batch b;
      collector.collect(policy, lcf, b);
      copo::wire::TrajectoryFragment f = copo::learner::to_fragment(
          b, {run_id, actor_id, sequence++, version, c.scene.scene, digest});
      copo::dds::write_with_retry(writer, &f);
    }
    spdlog::info("actor {} sent {} fragments", actor_id, sequence);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "copo_actor: error: %s\n", e.what());
    return 2;
  }
  return 0;
}
