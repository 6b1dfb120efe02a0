// copo_monitor: a live read-only view of a run (learner/run_monitor.h). It joins the run's
// partition and only reads heartbeats: it publishes nothing (the learner never counts it as an
// actor) and reads no policy or fragment, so it cannot slow or disturb the run.
#include <spdlog/sinks/stdout_color_sinks.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <thread>

#include "common/dds/topics.h"
#include "common/logging.h"
#include "common/stop_signal.h"
#include "idl/copoPubSubTypes.h"
#include "learner/monitor_options.h"
#include "learner/run_monitor.h"

int main(int argc, char** argv) {
  namespace L = copo::learner;
  using namespace std::chrono_literals;
  using Clock = std::chrono::steady_clock;
  CLI::App app{"Live read-only view of a run: the learner and its actors, from their heartbeats"};
  L::MonitorOptions o;
  L::add_monitor_options(app, o);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;  // --help: 0; bad flags: 2
  }
  try {
    // Logs to stderr: stdout carries the view (or JSON lines for scripts).
    spdlog::set_default_logger(spdlog::stderr_color_mt("copo_monitor"));
    copo::init_logging(o.log_level);
    copo::dds::DdsOptions dds_options = copo::dds::resolve_dds_flags(o.dds, "monitor");
    dds_options.partition = o.run_id;
    L::RunMonitor monitor(o.run_id, std::chrono::milliseconds(std::lround(o.actor_timeout * 1e3)));
    copo::dds::DdsNode node(dds_options);  // after the monitor: its listener outlives the node
    node.create_reader(
        node.topic(copo::dds::kHeartbeatTopic,
                   eprosima::fastdds::dds::TypeSupport(new copo::wire::HeartbeatPubSubType())),
        copo::dds::TopicKind::kStatus, &monitor);
    copo::install_stop_handlers();
    const bool clear_screen = !o.json && !o.once && ::isatty(STDOUT_FILENO);
    const auto start = Clock::now();
    const auto wait = std::chrono::milliseconds(std::lround(o.wait_s * 1e3));
    auto next = start + 1s;
    while (!copo::stop_requested()) {
      std::this_thread::sleep_for(50ms);
      const auto now = Clock::now();
      // --once: when the run is heard whole, or at the deadline; else once a second.
      const bool due = o.once
                           ? monitor.heard_whole_run(now, 1500ms) ||
                                 now - start >= (monitor.view(now).learner.heard ? wait + 3s : wait)
                           : now >= next;
      if (!due) continue;
      next += 1s;
      const L::RunView v = monitor.view(now);
      const std::string text = o.json ? L::render_json(v) + "\n" : L::render_text(v);
      std::fputs(((clear_screen ? "\033[H\033[2J" : "") + text).c_str(), stdout);
      std::fflush(stdout);
      if (o.once) break;
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "copo_monitor: error: %s\n", e.what());
    return 2;
  }
  return 0;
}
