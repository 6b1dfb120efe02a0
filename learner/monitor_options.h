#pragma once
// copo_monitor's command line (learner/copo_monitor_main.cpp): the run it watches, how it shows
// it, and the DDS flags it joins with.
#include <CLI/CLI.hpp>
#include <string>

#include "common/dds/dds_flags.h"

namespace copo::learner {

struct MonitorOptions {
  std::string run_id, log_level = "warn";
  double actor_timeout = 3.0;  // seconds without a heartbeat: gone
  double wait_s = 3.0;         // --once: for the learner's first heartbeat
  bool json = false, once = false;
  dds::DdsFlags dds;
};

// Registers every flag of copo_monitor on `app`, bound to `o`.
void add_monitor_options(CLI::App& app, MonitorOptions& o);

}  // namespace copo::learner
