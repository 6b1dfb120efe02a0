#include "learner/monitor_options.h"

namespace copo::learner {

void add_monitor_options(CLI::App& app, MonitorOptions& o) {
  app.add_option("--run-id", o.run_id, "the run's id (its DDS partition)")->required();
  app.add_option("--actor-timeout", o.actor_timeout, "seconds without a heartbeat: gone")
      ->check(CLI::PositiveNumber);
  app.add_flag("--json", o.json, "one JSON line per second instead of the terminal view");
  app.add_flag("--once", o.once,
               "one snapshot once the learner and the actors it counts alive are heard (at "
               "most --wait s without a learner, 3 s more with), then exit");
  app.add_option("--wait", o.wait_s,
                 "--once: seconds to wait for the learner's first heartbeat (default 3; "
                 "discovery takes longer on a loaded machine)")
      ->check(CLI::PositiveNumber);
  app.add_option("--log-level", o.log_level, "log level (stderr; default warn)");
  dds::add_dds_flags(app, o.dds);
}

}  // namespace copo::learner
