// copo_actor: a simulator actor of a distributed run (actor/actor_runtime.h): samples fragments
// with the latest policy from copo_learner and publishes them over Fast DDS.
#include <CLI/CLI.hpp>
#include <cstdio>

#include "actor/actor_runtime.h"
#include "actor/experiment_config.h"
#include "common/dds/dds_flags.h"
#include "common/logging.h"
#include "common/stop_signal.h"

int main(int argc, char** argv) {
  namespace L = copo::learner;
  CLI::App app{"Simulator actor: samples fragments for copo_learner"};
  std::string config_path, log_level;
  L::ActorSettings s;
  copo::dds::DdsFlags dds;
  app.add_option("--config", config_path, "experiment config (the learner's)")->required();
  app.add_option("--actor-id", s.actor_id, "this actor's id (also selects its seeds)")
      ->check(CLI::Range(0, 1 << 20));
  app.add_option("--run-id", s.run_id, "DDS partition of the run");
  app.add_option("--fragment-length", s.fragment_length,
                 "env steps per fragment (default: the config's fragment_length)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--scenes", s.scenes,
                 "scenes stepped by this actor, in turn (default: the config's num_envs)")
      ->check(CLI::Range(0, 64));
  app.add_option("--learner-timeout", s.learner_timeout,
                 "exit after this many seconds without a learner (0: wait for one forever)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--learner-silence", s.learner_silence,
                 "seconds without a learner heartbeat before pausing")
      ->check(CLI::PositiveNumber);
  app.add_option("--link-timeout", s.link_timeout,
                 "seconds the learner may be up without acknowledging this actor's fragments "
                 "before the actor reconnects as a new incarnation (0: never)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--run-ahead", s.run_ahead,
                 "asynchronous mode: how many batches (this actor's share of them) it may be "
                 "ahead of the learner; bounds staleness and leaves the CPU to the learner "
                 "(0: no bound)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--log-level", log_level, "log level");
  copo::dds::add_dds_flags(app, dds);
  CLI11_PARSE(app, argc, argv);
  try {
    copo::init_logging(log_level);
    s.dds = copo::dds::resolve_dds_flags(dds, "actor");
    L::Actor actor(s, L::load_experiment_file(config_path));
    copo::install_stop_handlers();
    const L::ActorSummary r = actor.run();
    spdlog::info("actor {} incarnation {:016x} sent {} fragments ({}), last policy version {}",
                 s.actor_id, r.incarnation, r.fragments_sent,
                 r.all_acknowledged ? "all acknowledged" : "not all acknowledged",
                 r.policy_version);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "copo_actor: error: %s\n", e.what());
    return 2;
  }
  return 0;
}
