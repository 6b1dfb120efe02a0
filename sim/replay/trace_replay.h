#pragma once
// Replays a MetaDrive trace in our simulator and measures how far apart the two are: the poses
// placed from the step-0 rows (and each later agent's first row), the recorded actions applied,
// then positions, headings, speeds, the step-0 observation and the agents' endings compared.
#include <optional>
#include <string>
#include <vector>

#include "sim/replay/metadrive_trace.h"

namespace copo::sim::replay {

struct BlockError {
  std::string name;  // "ego", "side_detector", "lane_line_detector", "navigation", "lidar", "rules"
  int begin = 0, end = 0;  // the block's columns
  double max_err = 0;
  int worst_index = -1;  // the column of the largest error
  double sum_err = 0;    // after step 0: the sum of the absolute errors, over `values` values
  long values = 0;
  long over = 0;  // after step 0: values more than 0.01 apart
};

struct EndingComparison {
  std::string agent;
  int metadrive_step = -1;        // -1: not ended within the window
  std::string metadrive_reasons;  // "crash+out_of_road", ...
  int ours_step = -1;
  std::string ours_reason;
  bool agree = false;
  // Ours when MetaDrive's agent ended: the road it is on (empty: off every lane), its s there,
  // and its destination road, so that an ending one side only can be read.
  std::string ours_road_at_md_end, ours_destination;
  double ours_s_at_md_end = -1;
};

struct ReplayReport {
  std::string kind;  // "dynamics" (one agent) or "multiagent"
  std::string scene;
  int steps = 0;
  int agents = 0;    // agents in the trace
  int unplaced = 0;  // agents whose pose lies on none of our lanes (not replayed)
  // Position error (m) at steps 10, 50, 200; multi-agent: the median over the agents alive in
  // both then. Empty when the trace is shorter.
  std::optional<double> pos_err_10, pos_err_50, pos_err_200;
  double heading_err_deg_max = 0;  // over the first 50 steps (and the agents alive in both)
  double speed_err_kmh_max = 0;
  double obs_err_max = 0;  // step 0, every agent, every value
  std::vector<BlockError> obs_blocks;
  // After step 0, where a trace row has its observation (recorded with --obs all) and the agent's
  // pose agrees with ours within 0.05 m and 0.5 degrees: the largest error per block, and over
  // how many agent-steps. Empty for traces with observations in first rows only.
  std::vector<BlockError> obs_blocks_later;
  int obs_later_samples = 0;
  // The share of agents whose first ending within the window has a reason MetaDrive gave and
  // a step within the tolerance, or that neither ended.
  double done_agreement = 1.0;
  std::vector<EndingComparison> endings;
  // Dynamics: per step, MetaDrive's and our pose and speed in our frame (copo_replay --per-step).
  struct StepPair {
    int step;
    double md_x, md_y, md_heading, md_speed_kmh, x, y, heading, speed_kmh;
  };
  std::vector<StepPair> per_step;
  // Multi-agent: each placed agent's step-0 observation, MetaDrive's and ours (--obs0), and
  // AGENT@STEP for the later ones compared (obs_blocks_later).
  struct ObsPair {
    std::string agent;
    std::vector<float> metadrive, ours;
  };
  std::vector<ObsPair> obs0;
};

struct ReplayOptions {
  std::string scene;  // our scene name
  int done_window = 100;
  int done_tolerance = 2;
  int delay_done = 25;  // MetaDrive's default multi-agent delay_done
  // Scene settings "key=value" applied last (e.g. the legacy options, to measure "before").
  std::vector<std::string> overrides;
};

ReplayReport replay_trace(const Trace& trace, const ReplayOptions& options);

// The report as one JSON object (copo_replay --json).
std::string to_json(const ReplayReport& report, bool with_endings);

}  // namespace copo::sim::replay
