// copo_monitor's view model (learner/run_monitor.h) from synthetic heartbeats: actors appear,
// policy lag, an actor silent past the timeout is gone, the learner's rejects land on their
// actors, foreign heartbeats are ignored, and the JSON line parses back (python3's json).
#include "learner/run_monitor.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <string>

namespace copo::learner {
namespace {

using namespace std::chrono_literals;
using Clock = RunMonitor::Clock;

wire::Heartbeat heartbeat(wire::Role role, long id, uint64_t version) {
  wire::Heartbeat h;
  h.schema_version(wire::kSchemaVersion);
  h.run_id("run-m");
  h.role(role);
  h.id(id);
  h.policy_version(version);
  h.host("host-" + std::to_string(id));
  h.pid(1000 + id);
  h.incarnation(0xabc0 + id);
  return h;
}

wire::Heartbeat learner_heartbeat(uint64_t version) {
  wire::Heartbeat h = heartbeat(wire::LEARNER, 0, version);
  h.env_steps(4000);
  h.target_env_steps(10000);
  h.env_steps_per_s(200);
  h.success_rate(0.25);
  h.lcf_mean_deg(12.5);
  h.lcf_std_deg(3.0);
  h.queued_fragments(2);
  h.actors_alive(3);
  h.busy_fraction(0.6);
  h.idle_fraction(0.3);
  h.rejected(5);
  wire::RejectCount r;
  r.actor_id(1);
  r.reason("stale policy");
  r.count(3);
  h.rejects().push_back(r);
  r.actor_id(77);  // never sent a heartbeat
  r.reason("malformed");
  r.count(2);
  h.rejects().push_back(r);
  return h;
}

const ActorView* find(const RunView& v, long id) {
  for (const ActorView& a : v.actors)
    if (a.id == id) return &a;
  return nullptr;
}

TEST(RunMonitor, ActorsAppearWithLagRatesAndRejects) {
  RunMonitor m("run-m", 5s);
  const Clock::time_point t0 = Clock::now();
  EXPECT_FALSE(m.heard_whole_run(t0, 0ms));
  for (int k = 0; k <= 4; ++k) {  // 2 s of heartbeats every 0.5 s
    const auto t = t0 + k * 500ms;
    m.observe(learner_heartbeat(10), t);
    wire::Heartbeat a0 = heartbeat(wire::ACTOR, 0, 9);
    a0.fragments_sent(10 + 2 * k);  // 4 fragments/s
    a0.busy_fraction(0.8);
    m.observe(a0, t);
    m.observe(heartbeat(wire::ACTOR, 1, 7), t);
    m.observe(heartbeat(wire::ACTOR, 2, 11), t);  // heard after a newer learner version
  }
  // --once's wait: the learner heard long enough, and the 3 actors it counts heard here.
  EXPECT_TRUE(m.heard_whole_run(t0 + 2100ms, 1500ms));
  EXPECT_FALSE(m.heard_whole_run(t0 + 1000ms, 1500ms));
  wire::Heartbeat counts_more = learner_heartbeat(10);
  counts_more.actors_alive(4);
  RunMonitor missing_one("run-m", 5s);
  missing_one.observe(counts_more, t0);
  missing_one.observe(heartbeat(wire::ACTOR, 0, 9), t0);
  EXPECT_FALSE(missing_one.heard_whole_run(t0 + 2s, 1500ms));
  const RunView v = m.view(t0 + 2100ms);
  EXPECT_TRUE(v.learner.heard && v.learner.alive);
  EXPECT_EQ(v.learner.iteration, 10u);
  EXPECT_EQ(v.learner.env_steps, 4000u);
  EXPECT_NEAR(v.learner.eta_s, 30.0, 1e-9);  // 6000 steps left at 200 / s
  EXPECT_DOUBLE_EQ(v.learner.lcf_mean_deg, 12.5);
  ASSERT_EQ(v.actors.size(), 4u);  // 0, 1, 2 and the never-heard 77
  EXPECT_EQ(find(v, 2)->policy_lag, 0);
  const ActorView* a0 = find(v, 0);
  const ActorView* a1 = find(v, 1);
  const ActorView* a77 = find(v, 77);
  ASSERT_TRUE(a0 && a1 && a77);
  EXPECT_TRUE(a0->alive && a1->alive);
  EXPECT_EQ(a0->host, "host-0");
  EXPECT_EQ(a0->pid, 1000u);
  EXPECT_EQ(a0->policy_lag, 1);
  EXPECT_EQ(a1->policy_lag, 3);
  EXPECT_NEAR(a0->fragments_per_s, 4.0, 1e-9);
  EXPECT_DOUBLE_EQ(a0->busy_fraction, 0.8);
  EXPECT_TRUE(a0->rejected.empty());
  EXPECT_EQ(a1->rejected.at("stale policy"), 3u);
  EXPECT_FALSE(a77->heard);
  EXPECT_EQ(a77->rejected.at("malformed"), 2u);
  const std::string text = render_text(v);
  EXPECT_NE(text.find("iteration 10"), std::string::npos) << text;
  EXPECT_NE(text.find("stale policy 3"), std::string::npos) << text;
}

TEST(RunMonitor, SilentActorIsGoneAfterTheTimeoutAndARestartIsANewIncarnation) {
  RunMonitor m("run-m", 5s);
  const Clock::time_point t0 = Clock::now();
  m.observe(learner_heartbeat(3), t0 + 6s);
  m.observe(heartbeat(wire::ACTOR, 0, 3), t0 + 6s);
  m.observe(heartbeat(wire::ACTOR, 1, 3), t0);  // then silent
  const RunView v = m.view(t0 + 6s);
  EXPECT_TRUE(find(v, 0)->alive);
  EXPECT_FALSE(find(v, 1)->alive);
  EXPECT_NEAR(find(v, 1)->age_s, 6.0, 1e-6);
  EXPECT_EQ(find(v, 1)->fragments_per_s, 0.0);
  EXPECT_FALSE(find(v, 1)->has_lag);  // a gone actor has no lag
  EXPECT_NE(render_text(v).find("gone (6 s)"), std::string::npos) << render_text(v);
  EXPECT_TRUE(m.view(t0 + 4s).actors[1].alive);  // within the timeout
  wire::Heartbeat again = heartbeat(wire::ACTOR, 1, 3);
  again.incarnation(0x5eed);
  m.observe(again, t0 + 7s);
  const ActorView* a1 = find(m.view(t0 + 7s), 1);
  EXPECT_TRUE(a1->alive);
  EXPECT_EQ(a1->incarnation, 0x5eedu);
}

TEST(RunMonitor, IgnoresOtherSchemaVersionsRunsAndTooManyActors) {
  RunMonitor m("run-m", 5s, /*max_actors=*/2);
  const auto t = Clock::now();
  wire::Heartbeat old = heartbeat(wire::ACTOR, 0, 1);
  old.schema_version(wire::kSchemaVersion - 1);
  wire::Heartbeat other = heartbeat(wire::ACTOR, 1, 1);
  other.run_id("run-other");
  m.observe(old, t);
  m.observe(other, t);
  for (long id = 2; id < 6; ++id) m.observe(heartbeat(wire::ACTOR, id, 1), t);
  const RunView v = m.view(t);
  EXPECT_FALSE(v.learner.heard);
  EXPECT_EQ(v.actors.size(), 2u);
  EXPECT_EQ(v.ignored, 4);
  EXPECT_NE(render_text(v).find("learner: not heard yet"), std::string::npos);
}

// Parses `json` with python3 and evaluates `expr` on it (bound to d); returns its printed value.
// Both go through files: no shell quoting.
std::string python_json(const std::string& json, const std::string& expr) {
  const std::string path = ::testing::TempDir() + "run_monitor_test.json";
  std::ofstream(path) << json;
  std::ofstream(path + ".expr") << expr;
  const std::string cmd =
      "python3 -c 'import json,sys; d=json.load(open(sys.argv[1])); "
      "print(eval(open(sys.argv[2]).read()))' " +
      path + " " + path + ".expr 2>&1";
  std::string out;
  if (FILE* p = ::popen(cmd.c_str(), "r")) {
    char buf[512];
    while (std::fgets(buf, sizeof buf, p)) out += buf;
    ::pclose(p);
  }
  std::remove(path.c_str());
  std::remove((path + ".expr").c_str());
  while (!out.empty() && out.back() == '\n') out.pop_back();
  return out;
}

TEST(RunMonitor, JsonParsesBackWithHostileStringsAndUnknownNumbers) {
  RunMonitor m("run-m", 5s);
  const auto t = Clock::now();
  const std::string evil = "evil\"host\\\n\x01\x1b[2J";
  wire::Heartbeat l = learner_heartbeat(10);
  l.host(evil);
  l.env_steps_per_s(std::numeric_limits<double>::quiet_NaN());
  l.lcf_std_deg(std::numeric_limits<double>::infinity());
  m.observe(l, t);
  m.observe(heartbeat(wire::ACTOR, 0, 8), t);
  const std::string json = render_json(m.view(t));
  EXPECT_EQ(json.find('\n'), std::string::npos);
  EXPECT_EQ(python_json(json, "d['learner']['host']"), evil);
  EXPECT_EQ(python_json(json,
                        "d['learner']['env_steps_per_s'], d['learner']['eta_s'], "
                        "d['learner']['lcf_std_deg']"),
            "(None, None, None)");
  EXPECT_EQ(python_json(json, "[(a['id'], a['heard'], a.get('policy_lag')) for a in d['actors']]"),
            "[(0, True, 2), (1, False, None), (77, False, None)]");
  EXPECT_EQ(python_json(json, "d['actors'][1]['rejected']"), "{'stale policy': 3}");
  EXPECT_EQ(python_json(json, "d['learner']['iteration'], d['run_id'], d['ignored_heartbeats']"),
            "(10, 'run-m', 0)");
  // The terminal never gets the control characters.
  const std::string text = render_text(m.view(t));
  EXPECT_EQ(text.find('\x1b'), std::string::npos);
}

}  // namespace
}  // namespace copo::learner
