// Which network interface a participant binds to: loopback alone unless hosts are named, read
// back from the kernel's socket table for this process's own sockets. And the Fast DDS log
// filter that keeps a foreign vendor's reader from flooding the log.
#include <gtest/gtest.h>
#include <spdlog/sinks/ringbuffer_sink.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <climits>
#include <fastdds/dds/log/Log.hpp>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "common/dds/dds_node.h"
#include "idl/copoPubSubTypes.h"

namespace copo {
namespace {

dds::DdsOptions udp_only(const std::string& run) {
  dds::DdsOptions o;
  o.domain = 60 + static_cast<int>((::getpid() + 17) % 40);
  o.partition = run + "-" + std::to_string(::getpid());
  o.shared_memory = false;  // UDP alone: every locator is a socket to look at
  return o;
}

TEST(DdsInterface, LoopbackUnlessHostsAreNamed) {
  dds::DdsOptions o;
  EXPECT_EQ(dds::bound_interface(o), "127.0.0.1");
  o.peers = {"10.0.0.2"};
  EXPECT_EQ(dds::bound_interface(o), "");
  o.peers.clear();
  o.discovery_server = "10.0.0.1:11811";
  EXPECT_EQ(dds::bound_interface(o), "");
  o.interface_address = "10.0.0.7";
  EXPECT_EQ(dds::bound_interface(o), "10.0.0.7");
  o.interface_address = "any";
  EXPECT_EQ(dds::bound_interface(o), "");
  o.discovery_server.clear();
  EXPECT_EQ(dds::bound_interface(o), "");
  for (const char* bad : {"eth0", "10.0.0.7:7400", "10.0.0"}) {
    o.interface_address = bad;
    try {
      dds::bound_interface(o);
      ADD_FAILURE() << "accepted --interface " << bad;
    } catch (const dds::DdsError& e) {
      EXPECT_NE(std::string(e.what()).find("--interface"), std::string::npos) << e.what();
    }
  }
}

// Local IPv4 addresses ("a.b.c.d") of this process's UDP sockets, from /proc/net/udp.
std::multiset<std::string> own_udp_addresses() {
  std::set<std::string> inodes;
  for (const auto& fd : std::filesystem::directory_iterator("/proc/self/fd")) {
    char buf[PATH_MAX];
    const ssize_t n = ::readlink(fd.path().c_str(), buf, sizeof(buf) - 1);
    if (n <= 0) continue;
    const std::string target(buf, static_cast<size_t>(n));
    if (target.rfind("socket:[", 0) == 0) inodes.insert(target.substr(8, target.size() - 9));
  }
  std::multiset<std::string> out;
  std::ifstream in("/proc/net/udp");
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    std::istringstream row(line);
    std::string sl, local, remote, st, queues, tr, retr, uid, timeout, inode;
    row >> sl >> local >> remote >> st >> queues >> tr >> retr >> uid >> timeout >> inode;
    if (!inodes.count(inode)) continue;
    const unsigned long a = std::stoul(local.substr(0, 8), nullptr, 16);  // little-endian
    out.insert(std::to_string(a & 0xff) + "." + std::to_string((a >> 8) & 0xff) + "." +
               std::to_string((a >> 16) & 0xff) + "." + std::to_string(a >> 24));
  }
  return out;
}

TEST(DdsInterface, DefaultNodeBindsLoopbackOnlyAndAnyBindsEverything) {
  using eprosima::fastdds::dds::TypeSupport;
  std::multiset<std::string> local;
  {
    dds::DdsNode node(udp_only("lo"));
    node.create_writer(node.topic("copo_heartbeat", TypeSupport(new wire::HeartbeatPubSubType())),
                       dds::TopicKind::kStatus);
    local = own_udp_addresses();
  }
  ASSERT_FALSE(local.empty());
  for (const std::string& a : local)
    EXPECT_TRUE(a == "127.0.0.1" || a == "239.255.0.1") << "a default node bound " << a;
  EXPECT_GE(local.count("127.0.0.1"), 2u);  // metatraffic and user unicast at least

  // The control: asked for every interface, the same node binds the wildcard address.
  dds::DdsOptions any = udp_only("any");
  any.interface_address = "any";
  dds::DdsNode node(any);
  node.create_writer(node.topic("copo_heartbeat", TypeSupport(new wire::HeartbeatPubSubType())),
                     dds::TopicKind::kStatus);
  EXPECT_GE(own_udp_addresses().count("0.0.0.0"), 1u);
}

TEST(DdsLog, UnknownWriterFragmentsAreShownAtPowersOfTen) {
  EXPECT_TRUE(dds::is_power_of_ten(1));
  EXPECT_TRUE(dds::is_power_of_ten(1000));
  EXPECT_FALSE(dds::is_power_of_ten(0));
  EXPECT_FALSE(dds::is_power_of_ten(20));
  EXPECT_FALSE(dds::is_power_of_ten(101));
  dds::route_fastdds_log_to_spdlog();
  auto previous = spdlog::default_logger();
  auto sink = std::make_shared<spdlog::sinks::ringbuffer_sink_mt>(4096);
  spdlog::set_default_logger(std::make_shared<spdlog::logger>("capture", sink));
  using eprosima::fastdds::dds::Log;
  for (int i = 0; i < 1000; ++i)
    Log::QueueLog("Reader 01.0f.00.00|0.0.1.4 received DATA_FRAG from unknown writer 02.0f",
                  Log::Context{__FILE__, __LINE__, __func__, "RTPS_MSG_IN"}, Log::Kind::Warning);
  Log::QueueLog("an unrelated warning", Log::Context{__FILE__, __LINE__, __func__, "RTPS"},
                Log::Kind::Warning);
  Log::Flush();
  spdlog::set_default_logger(previous);
  int frag_lines = 0, other = 0;
  for (const std::string& l : sink->last_formatted()) {
    if (l.find("DATA_FRAG from unknown writer") != std::string::npos) ++frag_lines;
    if (l.find("an unrelated warning") != std::string::npos) ++other;
  }
  EXPECT_EQ(frag_lines, 4);  // occurrences 1, 10, 100, 1000
  EXPECT_EQ(other, 1);
}

}  // namespace
}  // namespace copo
