#pragma once
// A trace recorded from MetaDrive 0.2.5 (the shared reference format: one CSV row per step and
// agent, optionally gzipped), in MetaDrive's own frame and units. See metadrive_frame.h for the
// mapping into ours.
#include <map>
#include <string>
#include <vector>

namespace copo::sim::replay {

struct TraceRow {
  int step = 0;  // 0: the state right after reset(); an agent's first row is its spawn pose
  std::string agent;
  double x = 0, y = 0, heading = 0, speed_kmh = 0;
  double steering = 0;  // normalised, after the action
  bool has_action = false;
  float act_steering = 0, act_throttle = 0;  // the action applied at this step
  bool done = false;
  bool crash_vehicle = false, crash_object = false, crash_building = false;
  bool out_of_road = false, arrive_dest = false, max_step = false;
  // The vehicle's drawn forces per wheel (N), when the trace records them (else 0).
  double max_engine_force = 0, max_brake_force = 0;
  std::vector<float> obs;
};

struct Trace {
  std::vector<TraceRow> rows;  // in file order: by step, then agent
  int last_step = 0;
  // The rows of each step, by index into rows.
  std::vector<std::vector<int>> by_step;
};

// Reads FILE.csv or FILE.csv.gz. Throws std::runtime_error naming the file, the line and the
// column for a missing column or an unparsable value.
Trace read_trace(const std::string& path);

}  // namespace copo::sim::replay
