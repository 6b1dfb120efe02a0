#pragma once
// A scene = an immutable road network (shared) + this mutable world state: the Bullet world,
// the agents and the counters. Multi-agent API: reset(seed), then step(actions by agent id).
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "common/random.h"
#include "sim/agent_state.h"
#include "sim/background_traffic.h"
#include "sim/lidar.h"
#include "sim/line_detector.h"
#include "sim/physics_world.h"
#include "sim/scene_catalog.h"
#include "sim/scene_config.h"
#include "sim/scene_rules.h"
#include "sim/sidewalks.h"
#include "sim/termination_tally.h"

namespace copo::sim {

struct AgentInfo {
  Termination termination = Termination::kNone;
  double x = 0, y = 0, heading = 0, speed_kmh = 0;
  OutOfRoadCause out_cause = OutOfRoadCause::kNone;  // with kOutOfRoad
  double route_progress = 0;                         // [0, 1] along the route
  int age = 0;
  bool on_route = true;  // on a lane of the route's current road (else another road's lane)
  int road = -1;         // the road the vehicle is located on, -1 off every lane
  int route_road = -1;   // the route's current road
};

struct AgentStep {
  AgentId id = -1;
  const float* obs = nullptr;  // obs_dim values; valid until the next step() or reset()
  float reward = 0.0f;
  bool done = false;
  bool spawned = false;  // this is the agent's first observation
  AgentInfo info;
};

struct StepResult {
  // Every agent that acted this step (done = true for those that ended) and every agent that
  // spawned in it, in spawn order.
  std::vector<AgentStep> agents;
  int episode_step = 0;
  bool episode_done = false;
  int obs_dim = 0;
};

// Places an agent by hand (tests, pictures): lane position, heading offset from the lane,
// initial speed, and a destination road (-1: drawn at random).
struct ManualSpawn {
  int road = -1;
  int lane = 0;
  double s = 4.0;
  double l = 0.0;
  double heading_offset = 0.0;
  double speed = 0.0;  // m/s
  int destination = -1;
  double engine_force = 0, brake_force = 0;  // per wheel; 0: as the scene draws them
};

struct VehicleView {
  AgentId id;
  double x, y, heading, length, width, speed_kmh;
  bool obstacle;  // crashed or out of road, waiting for removal
  Termination termination;
  bool rule_based = false;  // driven by the scene's rule-based driver, not a learning agent
  double z = 0;             // height of the chassis floor (still falling after a placement)
};

// Per-episode tallies of one population (learning agents, or rule-based vehicles).
struct PopulationCounts {
  int spawned = 0;
  TerminationTally ended;
};

// Wall-clock seconds spent in step(), split by phase (for benchmarks).
struct SceneTimings {
  double physics_s = 0;  // Bullet substeps and contact scan
  double step_s = 0;     // the whole step() call
};

class Scene {
 public:
  // Resolves and validates the config (throws ConfigError naming the field). `traffic` drives
  // the rule-based vehicles of mixed populations; without one, the IDM driver does.
  explicit Scene(const SceneConfig& config, std::unique_ptr<BackgroundTraffic> traffic = nullptr);
  // Scenes constructed in this process so far (a learner must build none: tests check it).
  static long constructed();
  ~Scene();

  const StepResult& reset(uint64_t seed);
  // Reset with hand-placed agents instead of random spawns (respawn still follows config).
  const StepResult& reset(uint64_t seed, std::span<const ManualSpawn> spawns);
  // Places one more agent by hand between steps, as a respawn would (replaying a recorded
  // trace's respawns, with config.respawn off); it acts from the next step on. Returns its id;
  // throws std::invalid_argument as reset(seed, spawns) does for a bad road or lane.
  AgentId place(const ManualSpawn& spawn);
  // Actions for agents that are not listed default to zero; ids of agents that already ended
  // are ignored; an id never spawned in this episode throws std::invalid_argument.
  const StepResult& step(std::span<const AgentAction> actions);
  // Benchmark hook: only the Bullet world (controls + substeps), no sensors, rewards, spawns.
  void step_physics_only(std::span<const AgentAction> actions);

  const StepResult& last() const { return result_; }
  int obs_dim() const { return obs_dim_; }
  // Index of the first lidar value in an observation.
  int lidar_offset() const { return obs_dim_ - lidar_.num_rays() - spec_.observation.rule_values; }
  const SceneConfig& config() const { return config_; }
  const SceneSpec& spec() const { return spec_; }
  // The scene plug-in's rule hooks and their state for this episode.
  const SceneRules& rules() const { return *rules_; }
  const RoadNetwork& network() const { return *network_; }
  int episode_step() const { return episode_step_; }
  bool episode_done() const { return result_.episode_done; }

  // Ids of agents that are alive now (they take actions in the next step).
  void alive_agents(std::vector<AgentId>& out) const;
  int num_alive() const;
  // Other agents of the last result within `radius` metres of agent `id` (for neighbourhood
  // rewards and mean-field critics).
  void agents_within(AgentId id, double radius, std::vector<AgentId>& out) const;
  // The live state of an agent that is still in the world (alive or obstacle), else nullptr.
  const AgentState* agent(AgentId id) const;
  // Every vehicle body in the world (for pictures).
  void vehicles(std::vector<VehicleView>& out) const;
  // Total agents spawned in this episode (ids are 0 .. spawned-1).
  int agents_spawned() const { return next_id_; }
  // Vehicles respawned on each road (by road id) in this episode, after the reset's initial
  // placement: the inflow the respawn rule gives each entry.
  const std::vector<int>& respawns_by_road() const { return respawns_by_road_; }
  const SceneTimings& timings() const { return timings_; }
  // This episode's tallies: rule_based = false for learning agents, true for the vehicles the
  // scene's rule-based driver controls (they never appear in step results).
  const PopulationCounts& counts(bool rule_based) const { return counts_[rule_based ? 1 : 0]; }
  void reset_timings() { timings_ = {}; }

 private:
  void clear_world();
  void apply_actions(std::span<const AgentAction> actions);
  // Returns nullptr when no destination is available (Parking Lot: no free space).
  // engine_force, brake_force: the vehicle's (0: drawn, or the fixed ones with uniform vehicles).
  AgentState* spawn(int road, int lane, double s, double l, double heading_offset, double speed,
                    int destination, double engine_force = 0, double brake_force = 0);
  int choose_destination(int road);
  // spawn() of a hand-placed agent, with its road and lane checked.
  AgentState& spawn_manual(const ManualSpawn& m);
  void update_localization(AgentState& a);
  // The continuous line a corner of the chassis is over (kNone: none that counts).
  OutOfRoadCause continuous_line_touched(const AgentState& a) const;
  void compute_reward_and_termination(AgentState& a);
  void respawn();
  bool slot_free(const SpawnSlot& slot) const;
  // A respawn may use the slot: the upstream one of its lane, free, and not a parking space
  // that an entering agent is heading for.
  bool spawnable(const SpawnSlot& slot) const;
  // Bookkeeping of the agent respawn() just placed on `road` (agents_.back()).
  void adopt_respawned(int road);
  void build_obstacles();
  // `self_obstacle`: the agent's own index in obstacles_ (skipped by its lidar), or -1.
  void write_observation(const AgentState& a, float* out, int self_obstacle) const;
  void finish_result();

  SceneConfig config_;
  SceneSpec spec_;
  std::shared_ptr<const RoadNetwork> network_;
  std::unique_ptr<LineDetector> side_detector_;       // continuous lines
  std::unique_ptr<LineDetector> lane_line_detector_;  // all lines
  SceneSpec::OutOfRoad out_of_road_;                  // what ends an agent as out of road
  std::unique_ptr<Sidewalks> sidewalks_;              // with out_of_road_.sidewalk
  std::vector<Obstacle> static_obstacles_;
  std::unique_ptr<PhysicsWorld> physics_;
  Lidar lidar_;
  Rng rng_;
  bool respawn_one_random_;  // respawn_rule "one_random", parsed once
  int obs_dim_ = 0;
  int episode_step_ = 0;
  AgentId next_id_ = 0;
  std::vector<int> respawns_by_road_;
  std::vector<const SpawnSlot*> free_slots_;  // respawn()'s buffer (no allocation per step)
  std::vector<AgentState> agents_;            // in spawn order; alive and obstacle agents
  std::vector<int> id_to_index_;              // agent id -> index in agents_, -1 when gone
  std::vector<Obstacle> obstacles_;
  std::vector<int> obstacle_of_agent_;            // index in agents_ -> index in obstacles_ (or -1)
  std::vector<Vec2> road_checkpoint_;             // road centre at the end of each road
  std::vector<Vec2> road_end_, road_end_across_;  // lane 0's end, and one lane width across
  std::vector<float> obs_buffer_;
  std::vector<int> result_agent_index_;
  std::vector<Action> pending_;        // this step's action per index in agents_
  std::vector<int> vehicle_to_agent_;  // physics handle -> index in agents_
  std::vector<int> candidates_;
  StepResult result_;
  SceneTimings timings_;
  PopulationCounts counts_[2];
  std::unique_ptr<SceneRules> rules_;
  std::unique_ptr<BackgroundTraffic> traffic_;  // drives the rule-based vehicles
};

}  // namespace copo::sim
