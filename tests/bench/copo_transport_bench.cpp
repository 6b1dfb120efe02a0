// copo_transport_bench: what the distributed runtime costs on top of Fast DDS.
//  1. fragments: K sender processes (the actors' path: Batch -> TrajectoryFragment, stream
//     writer with back-pressure) -> this process (the learner's path: queue hand-off, full
//     validation into a Batch); MB/s and fragments/s;
//  2. bare: the same number of bytes per sample as an opaque octet sequence, same transports and
//     QoS, a listener that takes and discards: the ceiling; the ratio ours / bare is the figure;
//  3. weights: policy updates to 2 actor processes, each validates and applies them and
//     acknowledges; round-trip latency p50 / p90 (an upper bound of the one-way delivery).
// Fragments are real: sampled from the Roundabout with `--agents` agents by an untrained policy.
// Usage: copo_transport_bench [--json] [--senders K] [--fragments N] [--repeats R] [--agents A]
//        [--fragment-length L] [--domain D] [--transport shm,udp|udp|shm]
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <set>
#include <thread>
#include <vector>

#include "actor/wire_format.h"
#include "common/dds/dds_flags.h"
#include "common/logging.h"
#include "idl/copoPubSubTypes.h"
#include "learner/local_trainer.h"

extern char** environ;

namespace {

using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;
using eprosima::fastdds::dds::TypeSupport;
namespace wire = copo::wire;

struct Args {
  int senders = 2, fragments = 60, repeats = 3, agents = 40, fragment_length = 200, rounds = 60;
  bool json = false;
  std::string role = "main", phase;
  int id = 0;
  copo::dds::DdsFlags dds;
};

copo::learner::TrainConfig bench_config(const Args& a, int id) {
  copo::learner::TrainConfig c;
  c.scene.scene = "roundabout";
  c.scene.num_agents = a.agents;
  c.scene = copo::sim::resolve_scene_config(c.scene);
  c.env_steps_per_batch = a.fragment_length;
  c.num_envs = 1;  // one scene, the batch's steps consecutive
  c.fragment_length = 0;
  c.seed = 11 + id;
  return c;
}

// Waits until `count()` reaches n or 30 s pass.
template <typename F>
bool wait_until(F count, int n) {
  const auto deadline = Clock::now() + 30s;
  while (count() < n) {
    if (Clock::now() > deadline) return false;
    std::this_thread::sleep_for(5ms);
  }
  return true;
}

int writer_matches(eprosima::fastdds::dds::DataWriter* w) {
  eprosima::fastdds::dds::PublicationMatchedStatus st;
  w->get_publication_matched_status(st);
  return st.current_count;
}

copo::dds::DdsOptions node_options(const Args& a, const std::string& phase) {
  copo::dds::DdsOptions o = copo::dds::resolve_dds_flags(a.dds, "bench");
  o.partition = "bench-" + phase;
  return o;
}

// ---- sender processes ----
int run_sender(const Args& a) {
  copo::dds::QueueReader<wire::PolicyUpdate> updates(4);  // outlives the node
  copo::dds::DdsNode node(node_options(a, a.phase));
  if (a.phase == "fragments" || a.phase == "bare") {
    // A real fragment: sampled once, sent `fragments` times (conversion included each time).
    copo::learner::TrainConfig c = bench_config(a, a.id);
    copo::learner::LocalTrainer trainer(c);
    copo::learner::Batch b;
    trainer.collector().collect(trainer.policy(), trainer.lcf(), b);
    const bool bare = a.phase == "bare";
    auto* topic =
        bare ? node.topic("bench_raw", TypeSupport(new wire::RawPayloadPubSubType()))
             : node.topic("bench_fragments", TypeSupport(new wire::TrajectoryFragmentPubSubType()));
    auto* w = node.create_writer(topic, copo::dds::TopicKind::kStream);
    if (!wait_until([&] { return writer_matches(w); }, 1)) return 3;
    wire::TrajectoryFragmentPubSubType fragment_type;
    wire::TrajectoryFragment probe =
        copo::learner::to_fragment(b, {"bench", a.id, 0, 0, "roundabout", 0});
    wire::RawPayload raw;
    raw.data(std::vector<uint8_t>(fragment_type.getSerializedSizeProvider(&probe)(), 0x5a));
    for (int k = 0; k < a.fragments; ++k) {
      if (bare) {
        raw.sequence_number(k);
        copo::dds::write_blocking(w, &raw, [] { return true; });
      } else {
        wire::TrajectoryFragment f = copo::learner::to_fragment(
            b, {"bench", a.id, static_cast<uint64_t>(k), 0, "roundabout", 0});
        copo::dds::write_blocking(w, &f, [] { return true; });
      }
    }
    // Stay until the receiver has acknowledged everything.
    return w->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(60, 0)) ==
                   ReturnCode_t::RETCODE_OK
               ? 0
               : 4;
  }
  // weights: apply every update and acknowledge it with a heartbeat carrying its version.
  copo::learner::TrainConfig c = bench_config(a, a.id);
  copo::nn::Mlp<float> policy({91, c.hidden, c.hidden, 4});
  copo::learner::LcfDistribution lcf;
  copo::dds::DdsNode& n = node;
  n.create_reader(n.topic("bench_policy", TypeSupport(new wire::PolicyUpdatePubSubType())),
                  copo::dds::TopicKind::kLatest, &updates);
  auto* ack = n.create_writer(n.topic("bench_ack", TypeSupport(new wire::HeartbeatPubSubType())),
                              copo::dds::TopicKind::kStream);
  // Matching is not symmetric: the learner side may see this writer before this writer sees
  // its reader, and a volatile writer drops what it writes before that. Wait for it.
  if (!wait_until([&] { return writer_matches(ack); }, 1)) return 3;
  const auto deadline = Clock::now() + 120s;
  while (Clock::now() < deadline) {
    auto u = updates.pop(100ms);
    if (!u) continue;
    copo::learner::apply_policy_update(*u, policy, lcf);
    wire::Heartbeat h;
    h.role(wire::ACTOR);
    h.id(a.id);
    h.policy_version(u->version());
    copo::dds::write_blocking(ack, &h, [] { return true; });
    if (u->version() == 0) break;  // version 0 ends the benchmark
  }
  // Keep the participant until the learner side has the last acknowledgement.
  std::this_thread::sleep_for(200ms);
  return 0;
}

// ---- the receiving (learner) side ----
std::vector<pid_t> spawn_senders(const Args& a, const std::string& phase, int count) {
  std::vector<pid_t> pids;
  for (int k = 0; k < count; ++k) {
    std::vector<std::string> args = {"/proc/self/exe",
                                     "--role",
                                     "sender",
                                     "--phase",
                                     phase,
                                     "--id",
                                     std::to_string(k),
                                     "--fragments",
                                     std::to_string(a.fragments),
                                     "--agents",
                                     std::to_string(a.agents),
                                     "--fragment-length",
                                     std::to_string(a.fragment_length),
                                     "--domain",
                                     std::to_string(a.dds.options.domain),
                                     "--transport",
                                     a.dds.transport};
    // The senders join exactly as the receiver does (a loopback-only sender cannot reach a
    // receiver that announces only its LAN address).
    auto pass = [&](const char* flag, const std::string& value) {
      if (value.empty()) return;
      args.push_back(flag);
      args.push_back(value);
    };
    pass("--secure", a.dds.options.secure_dir);
    pass("--interface", a.dds.options.interface_address);
    pass("--discovery-server", a.dds.options.discovery_server);
    for (const std::string& peer : a.dds.options.peers) pass("--peers", peer);
    std::vector<char*> argv;
    for (auto& s : args) argv.push_back(s.data());
    argv.push_back(nullptr);
    pid_t pid;
    if (posix_spawn(&pid, "/proc/self/exe", nullptr, nullptr, argv.data(), environ) != 0)
      throw std::runtime_error("cannot start a sender process");
    pids.push_back(pid);
  }
  return pids;
}

bool reap(const std::vector<pid_t>& pids) {
  bool ok = true;
  for (pid_t p : pids) {
    int status = 0;
    waitpid(p, &status, 0);
    ok = ok && WIFEXITED(status) && WEXITSTATUS(status) == 0;
  }
  return ok;
}

// On an error: the senders must not outlive the receiver (they would hold its output open).
struct SenderGuard {
  const std::vector<pid_t>& pids;
  bool reaped = false;
  bool reap_all() {
    reaped = true;
    return reap(pids);
  }
  ~SenderGuard() {
    if (reaped) return;
    for (pid_t p : pids) kill(p, SIGKILL);
    for (pid_t p : pids) waitpid(p, nullptr, 0);
  }
};

// Counts samples and bytes on the transport thread, for the bare baseline.
class DiscardingReader : public eprosima::fastdds::dds::DataReaderListener {
 public:
  void on_data_available(eprosima::fastdds::dds::DataReader* r) override {
    eprosima::fastdds::dds::SampleInfo info;
    wire::RawPayload p;
    while (r->take_next_sample(&p, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      if (count_ == 0) first_ = Clock::now();
      bytes_ += p.data().size();
      last_ = Clock::now();
      ++count_;
    }
  }
  std::atomic<long> count_{0};
  std::atomic<long> bytes_{0};
  Clock::time_point first_, last_;
};

struct Throughput {
  double mb_per_s = 0, fragments_per_s = 0, sample_mb = 0;
  long received = 0;
};

Throughput measure_fragments(const Args& a) {
  copo::dds::QueueReader<wire::TrajectoryFragment> inbox(256);
  Throughput t;
  {
    copo::dds::DdsNode node(node_options(a, "fragments"));
    node.create_reader(
        node.topic("bench_fragments", TypeSupport(new wire::TrajectoryFragmentPubSubType())),
        copo::dds::TopicKind::kStream, &inbox);
    const auto pids = spawn_senders(a, "fragments", a.senders);
    SenderGuard guard{pids};
    wire::TrajectoryFragmentPubSubType type;
    const long total = static_cast<long>(a.senders) * a.fragments;
    Clock::time_point first{}, last{};
    double bytes = 0;
    // Clock from the first arrival: the senders' sampling before it is not transport.
    while (t.received < total) {
      auto f = inbox.pop(30s);
      if (!f) break;
      if (t.received == 0) first = Clock::now();
      bytes += type.getSerializedSizeProvider(f.get())();
      const copo::learner::Batch b = copo::learner::from_fragment(*f);  // the learner's checks
      if (b.size() == 0) break;
      last = Clock::now();
      ++t.received;
    }
    // First sample's time is not covered by [first, last]: count n-1 samples over it.
    const double seconds = std::chrono::duration<double>(last - first).count();
    t.sample_mb = bytes / t.received / 1e6;
    t.mb_per_s = (t.received > 1 ? bytes * (t.received - 1) / t.received : 0) / 1e6 / seconds;
    t.fragments_per_s = (t.received - 1) / seconds;
    if (!guard.reap_all()) throw std::runtime_error("fragments: a sender process failed");
  }
  return t;
}

Throughput measure_bare(const Args& a) {
  DiscardingReader sink;
  Throughput t;
  {
    copo::dds::DdsNode node(node_options(a, "bare"));
    node.create_reader(node.topic("bench_raw", TypeSupport(new wire::RawPayloadPubSubType())),
                       copo::dds::TopicKind::kStream, &sink);
    const auto pids = spawn_senders(a, "bare", a.senders);
    SenderGuard guard{pids};
    const long total = static_cast<long>(a.senders) * a.fragments;
    const auto deadline = Clock::now() + 120s;
    while (sink.count_ < total && Clock::now() < deadline) std::this_thread::sleep_for(1ms);
    t.received = sink.count_;
    const double seconds = std::chrono::duration<double>(sink.last_ - sink.first_).count();
    const double bytes = static_cast<double>(sink.bytes_);
    t.sample_mb = bytes / t.received / 1e6;
    t.mb_per_s = bytes * (t.received - 1) / t.received / 1e6 / seconds;
    t.fragments_per_s = (t.received - 1) / seconds;
    if (!guard.reap_all()) throw std::runtime_error("bare: a sender process failed");
  }
  return t;
}

struct Latency {
  double p50_ms = 0, p90_ms = 0, max_ms = 0, mb = 0;
  int rounds = 0, resent = 0;
};

Latency measure_weights(const Args& a) {
  copo::dds::QueueReader<wire::Heartbeat> acks(64);
  Latency out;
  std::vector<double> ms;
  {
    copo::dds::DdsNode node(node_options(a, "weights"));
    auto* w = node.create_writer(
        node.topic("bench_policy", TypeSupport(new wire::PolicyUpdatePubSubType())),
        copo::dds::TopicKind::kLatest);
    node.create_reader(node.topic("bench_ack", TypeSupport(new wire::HeartbeatPubSubType())),
                       copo::dds::TopicKind::kStream, &acks);
    const int actors = 2;
    const auto pids = spawn_senders(a, "weights", actors);
    SenderGuard guard{pids};
    if (!wait_until([&] { return writer_matches(w); }, actors) ||
        !wait_until([&] { return acks.matched(); }, actors))
      throw std::runtime_error("weights: the actor processes did not match");
    copo::learner::TrainConfig c = bench_config(a, 0);
    copo::nn::Mlp<float> policy({91, c.hidden, c.hidden, 4});
    copo::Rng rng(5);
    policy.init_normc(rng);
    copo::learner::LcfDistribution lcf;
    wire::PolicyUpdatePubSubType type;
    for (int r = 1; r <= a.rounds + 1; ++r) {
      const uint64_t version = r <= a.rounds ? r : 0;  // 0: the end
      wire::PolicyUpdate u =
          copo::learner::to_policy_update(policy, lcf, version, "bench", -1, 40, 0);
      out.mb = type.getSerializedSizeProvider(&u)() / 1e6;
      const auto t0 = Clock::now();
      copo::dds::write_blocking(w, &u, [] { return true; });
      // Who has acknowledged; a missing acknowledgement after 3 s gets the update again (and is
      // counted: a healthy transport resends nothing).
      std::set<int32_t> acked;
      int tries = 1;
      while (static_cast<int>(acked.size()) < actors) {
        auto h = acks.pop(3s);
        if (!h) {
          if (++tries > 5)
            throw std::runtime_error("weights: update " + std::to_string(version) +
                                     " was not acknowledged by " +
                                     std::to_string(actors - acked.size()) + " of " +
                                     std::to_string(actors) + " actors, 4 times resent");
          ++out.resent;
          copo::dds::write_blocking(w, &u, [] { return true; });
          continue;
        }
        if (h->policy_version() == version) acked.insert(h->id());
      }
      if (version != 0)
        ms.push_back(std::chrono::duration<double>(Clock::now() - t0).count() * 1e3);
      std::this_thread::sleep_for(10ms);  // spaced like real updates, not a burst
    }
    guard.reap_all();
  }
  std::sort(ms.begin(), ms.end());
  out.rounds = static_cast<int>(ms.size());
  out.p50_ms = ms[ms.size() / 2];
  out.p90_ms = ms[ms.size() * 9 / 10];
  out.max_ms = ms.back();
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Fast DDS transport benchmark of the actor -> learner runtime"};
  Args a;
  app.add_flag("--json", a.json, "print JSON");
  app.add_option("--senders", a.senders, "actor processes sending fragments")
      ->check(CLI::Range(1, 16));
  app.add_option("--fragments", a.fragments, "fragments per sender")->check(CLI::Range(2, 10000));
  app.add_option("--agents", a.agents, "agents in the sampled Roundabout")
      ->check(CLI::Range(1, 60));
  app.add_option("--fragment-length", a.fragment_length, "env steps per fragment")
      ->check(CLI::PositiveNumber);
  app.add_option("--repeats", a.repeats, "alternating ours / bare measurements (medians)")
      ->check(CLI::Range(1, 50));
  app.add_option("--rounds", a.rounds, "policy updates timed")->check(CLI::Range(5, 10000));
  app.add_option("--role", a.role)->group("");
  app.add_option("--phase", a.phase)->group("");
  app.add_option("--id", a.id)->group("");
  copo::dds::add_dds_flags(app, a.dds);
  CLI11_PARSE(app, argc, argv);
  try {
    copo::init_logging("warn");
    Eigen::setNbThreads(1);
    if (a.role == "sender") return run_sender(a);
    if (a.dds.options.domain == 0) a.dds.options.domain = 70 + getpid() % 20;
    // Alternating, so that a load change on the machine hits both; medians reported.
    std::vector<Throughput> o, b;
    for (int r = 0; r < a.repeats; ++r) {
      o.push_back(measure_fragments(a));
      b.push_back(measure_bare(a));
    }
    auto median = [](std::vector<Throughput> v) {
      std::sort(v.begin(), v.end(),
                [](const Throughput& x, const Throughput& y) { return x.mb_per_s < y.mb_per_s; });
      return v[v.size() / 2];
    };
    const Throughput ours = median(o), bare = median(b);
    const Latency lat = measure_weights(a);
    const double ratio = ours.mb_per_s / bare.mb_per_s;
    if (a.json) {
      std::printf(
          "{\"senders\": %d, \"fragments_per_sender\": %d, \"agents\": %d, \"fragment_length\": "
          "%d, "
          "\"transport\": \"%s\", \"secure\": %s, \"repeats\": %d, \"fragment_mb\": %.3f,\n"
          " \"fragments\": {\"received\": %ld, \"mb_per_s\": %.1f, \"fragments_per_s\": %.1f},\n"
          " \"bare_dds\": {\"received\": %ld, \"mb_per_s\": %.1f, \"samples_per_s\": %.1f},\n"
          " \"ratio_to_bare\": %.3f,\n"
          " \"weights\": {\"actors\": 2, \"mb\": %.3f, \"rounds\": %d, \"round_trip_p50_ms\": "
          "%.3f, "
          "\"round_trip_p90_ms\": %.3f, \"round_trip_max_ms\": %.3f, \"resent\": %d}}\n",
          a.senders, a.fragments, a.agents, a.fragment_length, a.dds.transport.c_str(),
          a.dds.options.secure_dir.empty() ? "false" : "true", a.repeats, ours.sample_mb,
          ours.received, ours.mb_per_s, ours.fragments_per_s, bare.received, bare.mb_per_s,
          bare.fragments_per_s, ratio, lat.mb, lat.rounds, lat.p50_ms, lat.p90_ms, lat.max_ms,
          lat.resent);
    } else {
      std::printf("fragments (%.2f MB, %d senders): %.0f MB/s, %.1f fragments/s\n", ours.sample_mb,
                  a.senders, ours.mb_per_s, ours.fragments_per_s);
      std::printf("bare Fast DDS, same bytes:      %.0f MB/s (ours / bare = %.2f)\n", bare.mb_per_s,
                  ratio);
      std::printf(
          "weights (%.2f MB) to 2 actors, applied and acknowledged: p50 %.2f ms, p90 %.2f "
          "ms\n",
          lat.mb, lat.p50_ms, lat.p90_ms);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "copo_transport_bench: error: %s\n", e.what());
    return 2;
  }
  return 0;
}
