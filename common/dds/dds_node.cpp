#include "common/dds/dds_node.h"

#include <fastdds/rtps/attributes/ServerAttributes.h>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <climits>
#include <cstdlib>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/log/Log.hpp>
#include <memory>
#include <thread>

#include "common/dds/shm_space.h"

namespace copo::dds {
namespace fdds = eprosima::fastdds::dds;
namespace {

class SpdlogConsumer : public eprosima::fastdds::dds::LogConsumer {
 public:
  void Consume(const eprosima::fastdds::dds::Log::Entry& entry) override {
    // 2.9.1 logs this when a discovery buffer sent to a port nobody reads is recycled, once per
    // new peer (eProsima/Fast-DDS#6206); our 64 MB segments are far above any sample.
    // And under DDS Security, for every sample sent to a peer whose handshake has not finished
    // (the sample waits and is resent): hundreds of lines per new peer.
    if (entry.message.find("Buffer is being invalidated") != std::string::npos ||
        entry.message.find("No key material yet") != std::string::npos) {
      spdlog::debug("[fastdds] {}", entry.message);
      return;
    }
    // A reader of another vendor on the domain (Cyclone DDS, tried) makes 2.9.1 log this about
    // a thousand times a run: a writer whose matched readers have different entity ids sends its
    // DATA_FRAGs to ENTITYID_UNKNOWN, and our best-effort readers see fragments of a writer they
    // never matched. Harmless; shown at the 1st, 10th, 100th, ... occurrence only.
    if (entry.message.find("DATA_FRAG from unknown writer") != std::string::npos) {
      const long n = ++unknown_writer_frags_;
      if (!is_power_of_ten(n)) {
        spdlog::debug("[fastdds] {}", entry.message);
        return;
      }
      spdlog::warn(
          "[fastdds] {} (occurrence {}; shown at 1, 10, 100, ...: fragments addressed to another "
          "vendor's reader on the domain, harmless)",
          entry.message, n);
      return;
    }
    const std::string text = std::string("[fastdds ") +
                             (entry.context.category ? entry.context.category : "") + "] " +
                             entry.message;
    if (entry.kind == eprosima::fastdds::dds::Log::Kind::Error)
      spdlog::error("{}", text);
    else
      spdlog::warn("{}", text);
  }

 private:
  std::atomic<long> unknown_writer_frags_{0};
};

}  // namespace

bool is_power_of_ten(long n) {
  if (n < 1) return false;
  while (n % 10 == 0) n /= 10;
  return n == 1;
}

void route_fastdds_log_to_spdlog() {
  static std::once_flag once;
  std::call_once(once, [] {
    fdds::Log::ClearConsumers();
    fdds::Log::RegisterConsumer(std::make_unique<SpdlogConsumer>());
    fdds::Log::SetVerbosity(fdds::Log::Kind::Warning);
    // Fast DDS's logging thread calls spdlog: stop it at exit before spdlog's loggers are
    // destroyed (registered after spdlog's registry exists, so it runs first; a race TSan saw).
    spdlog::default_logger();
    std::atexit([] {
      fdds::Log::Flush();
      fdds::Log::KillThread();
    });
  });
}

void parse_ipv4_endpoint(const std::string& text, const std::string& what, std::string* ip,
                         int* port) {
  auto all_digits = [](const std::string& x, size_t max_len) {
    return !x.empty() && x.size() <= max_len &&
           x.find_first_not_of("0123456789") == std::string::npos;
  };
  const size_t colon = text.find(':');
  *ip = text.substr(0, colon);
  *port = 0;
  int parts = 0;
  bool ok = true;
  size_t start = 0;
  while (ok) {
    const size_t dot = ip->find('.', start);
    const std::string part = ip->substr(start, dot == std::string::npos ? dot : dot - start);
    ok = all_digits(part, 3) && std::stoi(part) <= 255;
    ++parts;
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  if (!ok || parts != 4)
    throw DdsError(what + ": '" + text + "' is not an IPv4 address (a.b.c.d or a.b.c.d:port)");
  if (colon != std::string::npos) {
    const std::string p = text.substr(colon + 1);
    if (!all_digits(p, 5) || std::stoi(p) < 1 || std::stoi(p) > 65535)
      throw DdsError(what + ": port '" + p + "' in '" + text + "' is not in 1..65535");
    *port = std::stoi(p);
  }
}

std::string bound_interface(const DdsOptions& o) {
  if (o.interface_address.empty())
    return o.discovery_server.empty() && o.peers.empty() ? "127.0.0.1" : "";
  if (o.interface_address == "any") return "";
  std::string ip;
  int port = 0;
  parse_ipv4_endpoint(o.interface_address, "--interface", &ip, &port);
  if (port != 0)
    throw DdsError("--interface: '" + o.interface_address + "' takes an address, not a port");
  return ip;
}

int first_unused_participant_id(int domain, int max_id, const std::string& shm_dir_prefix,
                                const std::set<int>& skip) {
  // RTPS well-known ports (PB 7400, DG 250, PG 2, d1 10, d3 11).
  const int base = 7400 + 250 * domain;
  for (int id = 0; id < max_id; ++id) {
    if (skip.count(id)) continue;
    const int meta = base + 10 + 2 * id, user = base + 11 + 2 * id;
    if (::access((shm_dir_prefix + "port" + std::to_string(meta)).c_str(), F_OK) != 0 &&
        ::access((shm_dir_prefix + "port" + std::to_string(user)).c_str(), F_OK) != 0)
      return id;
  }
  return -1;
}

namespace {

// Points the participant at the role's certificate, key and signed documents in `dir`; every
// file is checked first so that a wrong directory or role is named here, not lost in Fast DDS.
void add_security(const std::string& dir_in, const std::string& role,
                  fdds::DomainParticipantQos& pqos) {
  if (role != "learner" && role != "actor" && role != "monitor" && role != "bench")
    throw DdsError("--secure: role '" + role + "' is not learner | actor | monitor | bench");
  char resolved[PATH_MAX];
  if (::realpath(dir_in.c_str(), resolved) == nullptr)
    throw DdsError("--secure: no directory " + dir_in +
                   " (create it with deploy/security/make_certs.sh " + dir_in + ")");
  const std::string dir = resolved;
  auto file = [&](const std::string& name) {
    const std::string path = dir + "/" + name;
    if (::access(path.c_str(), R_OK) != 0)
      throw DdsError("--secure: cannot read " + path +
                     " (deploy/security/make_certs.sh writes it)");
    return "file://" + path;
  };
  auto& props = pqos.properties().properties();
  auto set = [&](const std::string& k, const std::string& v) { props.emplace_back(k, v); };
  set("dds.sec.auth.plugin", "builtin.PKI-DH");
  set("dds.sec.auth.builtin.PKI-DH.identity_ca", file("ca_cert.pem"));
  set("dds.sec.auth.builtin.PKI-DH.identity_certificate", file(role + "_cert.pem"));
  set("dds.sec.auth.builtin.PKI-DH.private_key", file(role + "_key.pem"));
  set("dds.sec.access.plugin", "builtin.Access-Permissions");
  set("dds.sec.access.builtin.Access-Permissions.permissions_ca", file("ca_cert.pem"));
  set("dds.sec.access.builtin.Access-Permissions.governance", file("governance.smime"));
  set("dds.sec.access.builtin.Access-Permissions.permissions",
      file("permissions_" + role + ".smime"));
  set("dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
}

// Participant ids of this process's live nodes (Fast DDS refuses a second one with the same id).
std::mutex& ids_mu() {
  static std::mutex mu;
  return mu;
}
std::set<int>& ids_in_use() {
  static std::set<int> ids;
  return ids;
}

}  // namespace

DdsNode::DdsNode(const DdsOptions& o) : options_(o) {
  if (o.domain < 0 || o.domain > 101)
    throw DdsError("DDS domain " + std::to_string(o.domain) + " outside 0..101");
  if (!o.shared_memory && !o.udp)
    throw DdsError("DDS: at least one transport (shared memory or UDP) is needed");
  route_fastdds_log_to_spdlog();
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  fdds::DomainParticipantQos pqos;  // built here, not read from the factory defaults
  const std::string interface = bound_interface(o);
  if (!o.profile_file.empty()) {
    if (factory->load_XML_profiles_file(o.profile_file) != ReturnCode_t::RETCODE_OK)
      throw DdsError("DDS: cannot load the XML profiles in " + o.profile_file);
    if (factory->get_participant_qos_from_profile(o.profile_name, pqos) != ReturnCode_t::RETCODE_OK)
      throw DdsError("DDS: no participant profile '" + o.profile_name + "' in " + o.profile_file);
    // The profile's UDP transports are kept to the interface too, unless it names its own.
    for (auto& t : pqos.transport().user_transports)
      if (auto u = std::dynamic_pointer_cast<eprosima::fastdds::rtps::UDPv4TransportDescriptor>(t))
        if (u->interfaceWhiteList.empty() && !interface.empty())
          u->interfaceWhiteList.push_back(interface);
    if (pqos.transport().use_builtin_transports && !interface.empty())
      spdlog::warn(
          "DDS: the profile {} uses the built-in transports, which bind every interface; "
          "--interface {} does not apply to them",
          o.profile_file, interface);
  } else {
    pqos.name("copo");
    pqos.transport().use_builtin_transports = false;
    // The segments of killed processes first: they hold /dev/shm space. (Their ports stay: they
    // keep the next process off the dead one's participant id.)
    const ShmCleanup cleaned = remove_dead_shm_files();
    if (cleaned.segments > 0)
      spdlog::info("DDS: removed the shared-memory files of dead processes: {} segments ({} MB)",
                   cleaned.segments, cleaned.bytes >> 20);
    bool udp = o.udp;
    if (o.shared_memory) {
      const ShmChoice c = choose_shm_segment();
      if (c.use) {
        auto shm = std::make_shared<eprosima::fastdds::rtps::SharedMemTransportDescriptor>();
        shm->segment_size(c.segment_bytes);
        pqos.transport().user_transports.push_back(shm);
        if (c.reason.empty())
          spdlog::debug("DDS: shared-memory segment {} MB", c.segment_bytes >> 20);
        else
          spdlog::info("DDS: shared-memory segment {} MB, smaller than 64 MB: {}",
                       c.segment_bytes >> 20, c.reason);
      } else {
        spdlog::warn(
            "DDS: shared memory off, UDP only: {}. Mapping a segment anyway would end in SIGBUS. "
            "Fix: give the container more shared memory (docker run --shm-size=1g; Kubernetes: "
            "an emptyDir with medium Memory at /dev/shm), or run with --transport udp",
            c.reason);
        udp = true;
      }
    }
    if (udp) {
      auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
      udp->sendBufferSize = 4 * 1024 * 1024;
      udp->receiveBufferSize = 4 * 1024 * 1024;
      // Static peers: ids 0..15 of each are tried (a restarted process may take a higher id).
      udp->maxInitialPeersRange = 16;
      // One interface: every socket binds to it, only its address is announced, and the
      // multicast group is joined there alone (on loopback, no LAN host can see the run).
      if (!interface.empty()) udp->interfaceWhiteList.push_back(interface);
      pqos.transport().user_transports.push_back(udp);
    }
  }
  using eprosima::fastrtps::rtps::IPLocator;
  using eprosima::fastrtps::rtps::Locator_t;
  auto& builtin = pqos.wire_protocol().builtin;
  if (!o.discovery_server.empty()) {
    std::string ip;
    int port = 0;
    parse_ipv4_endpoint(o.discovery_server, "--discovery-server", &ip, &port);
    eprosima::fastrtps::rtps::RemoteServerAttributes server;
    eprosima::fastrtps::rtps::get_server_client_default_guidPrefix(0, server.guidPrefix);
    Locator_t loc;
    IPLocator::setIPv4(loc, ip);
    loc.port = port > 0 ? port : 11811;
    server.metatrafficUnicastLocatorList.push_back(loc);
    builtin.discovery_config.discoveryProtocol =
        eprosima::fastrtps::rtps::DiscoveryProtocol_t::CLIENT;
    builtin.discovery_config.m_DiscoveryServers.push_back(server);
  }
  for (const std::string& peer : o.peers) {
    std::string ip;
    int port = 0;
    parse_ipv4_endpoint(peer, "--peers", &ip, &port);
    Locator_t loc;
    IPLocator::setIPv4(loc, ip);
    if (port > 0) loc.port = port;
    builtin.initialPeersList.push_back(loc);
  }
  if (!o.secure_dir.empty()) add_security(o.secure_dir, o.secure_role, pqos);
  // Held from the choice of the id until the participant's ports (and their files) exist, so
  // that a process starting beside this one sees them (shm_space.h).
  std::unique_ptr<ShmDirLock> host_lock;
  if (pqos.wire_protocol().participant_id < 0) {
    host_lock = std::make_unique<ShmDirLock>();
    if (!host_lock->held() && ::access("/dev/shm", F_OK) == 0)
      spdlog::warn(
          "DDS: another process has held the lock on /dev/shm for 10 s; choosing the participant "
          "id without it (a process starting at the same time may take the same one)");
    std::lock_guard<std::mutex> lock(ids_mu());
    const int id = first_unused_participant_id(o.domain, 64, "/dev/shm/fastrtps_", ids_in_use());
    if (id < 0)
      spdlog::warn(
          "DDS: every participant id of domain {} has shared-memory leftovers of killed "
          "processes (/dev/shm/fastrtps_port{}..{}); remove them while no process of the domain "
          "runs, or a restarted process may not be heard",
          o.domain, 7400 + 250 * o.domain + 10, 7400 + 250 * o.domain + 10 + 2 * 64 + 1);
    pqos.wire_protocol().participant_id = id;
    if (id >= 0) ids_in_use().insert(id);  // reserved now: another thread may be creating one
  }
  participant_ = factory->create_participant(o.domain, pqos);
  host_lock.reset();
  participant_id_ = pqos.wire_protocol().participant_id;
  if (!participant_) {
    std::lock_guard<std::mutex> lock(ids_mu());
    ids_in_use().erase(participant_id_);
    throw DdsError("DDS: cannot create a participant on domain " + std::to_string(o.domain) +
                   (o.secure_dir.empty()
                        ? std::string()
                        : " with the security material in " + o.secure_dir + " (role " +
                              o.secure_role + "; see the Fast DDS error above)"));
  }
  spdlog::info("DDS: participant id {} on domain {}", participant_id_, o.domain);
  fdds::PublisherQos pub_qos = fdds::PUBLISHER_QOS_DEFAULT;
  fdds::SubscriberQos sub_qos = fdds::SUBSCRIBER_QOS_DEFAULT;
  if (!o.partition.empty()) {
    pub_qos.partition().push_back(o.partition.c_str());
    sub_qos.partition().push_back(o.partition.c_str());
  }
  publisher_ = participant_->create_publisher(pub_qos);
  subscriber_ = participant_->create_subscriber(sub_qos);
  if (!publisher_ || !subscriber_) throw DdsError("DDS: cannot create the publisher / subscriber");
}

DdsNode::~DdsNode() {
  if (!participant_) return;
  {
    std::lock_guard<std::mutex> lock(ids_mu());
    ids_in_use().erase(participant_id_);
  }
  // Deleting every entity leaves no shared-memory files behind.
  participant_->delete_contained_entities();
  fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
}

fdds::Topic* DdsNode::topic(const std::string& name, fdds::TypeSupport type) {
  if (participant_->find_type(type.get_type_name()).empty() &&
      type.register_type(participant_) != ReturnCode_t::RETCODE_OK) {
    throw DdsError("DDS: cannot register type " + type.get_type_name());
  }
  fdds::Topic* t = participant_->create_topic(name, type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
  if (!t) throw DdsError("DDS: cannot create topic " + name);
  topics_.push_back(t);
  return t;
}

namespace {

// The QoS that writers and readers of one topic kind share (DataWriterQos and DataReaderQos
// have the same policy accessors).
template <typename Qos>
void topic_kind_qos(Qos& q, TopicKind kind, int stream_depth) {
  q.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
  // Unbounded sequences: the generated max size would make preallocated writes fail.
  q.endpoint().history_memory_policy =
      eprosima::fastrtps::rtps::PREALLOCATED_WITH_REALLOC_MEMORY_MODE;
  if (kind == TopicKind::kStream) {
    q.history().kind = fdds::KEEP_ALL_HISTORY_QOS;
    q.resource_limits().max_samples = stream_depth;
    q.resource_limits().max_instances = 1;
    q.resource_limits().max_samples_per_instance = stream_depth;
    q.durability().kind = fdds::VOLATILE_DURABILITY_QOS;
  } else if (kind == TopicKind::kLatest) {
    q.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
    q.history().depth = 1;
    q.durability().kind = fdds::TRANSIENT_LOCAL_DURABILITY_QOS;
  } else {  // status: a lost heartbeat is replaced by the next one
    q.reliability().kind = fdds::BEST_EFFORT_RELIABILITY_QOS;
    q.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
    q.history().depth = 8;
    q.durability().kind = fdds::VOLATILE_DURABILITY_QOS;
  }
}

}  // namespace

fdds::DataWriter* DdsNode::create_writer(fdds::Topic* t, TopicKind kind) {
  fdds::DataWriterQos q = fdds::DATAWRITER_QOS_DEFAULT;
  topic_kind_qos(q, kind, options_.stream_depth);
  q.reliable_writer_qos().times.heartbeatPeriod =
      eprosima::fastrtps::Duration_t(0, 50 * 1000 * 1000);
  // A full stream history blocks write() this long before it returns false (then the caller
  // decides whether to keep waiting: back-pressure from a busy learner).
  q.reliability().max_blocking_time = eprosima::fastrtps::Duration_t(0, 200 * 1000 * 1000);
  fdds::DataWriter* w = publisher_->create_datawriter(t, q);
  if (!w)
    throw DdsError("DDS: cannot create a writer on " + t->get_name() +
                   (options_.secure_dir.empty()
                        ? std::string()
                        : " (the permissions of role " + options_.secure_role + " may forbid it)"));
  return w;
}

fdds::DataReader* DdsNode::create_reader(fdds::Topic* t, TopicKind kind,
                                         fdds::DataReaderListener* listener) {
  fdds::DataReaderQos q = fdds::DATAREADER_QOS_DEFAULT;
  topic_kind_qos(q, kind, options_.stream_depth);
  fdds::DataReader* r = subscriber_->create_datareader(t, q, listener);
  if (!r)
    throw DdsError("DDS: cannot create a reader on " + t->get_name() +
                   (options_.secure_dir.empty()
                        ? std::string()
                        : " (the permissions of role " + options_.secure_role + " may forbid it)"));
  return r;
}

bool write_with_retry(fdds::DataWriter* writer, void* sample, int attempts) {
  for (int i = 0; i < attempts; ++i) {
    if (writer->write(sample)) return true;
    std::this_thread::sleep_for(
        std::chrono::milliseconds(i));  // an immediate retry usually succeeds
  }
  spdlog::warn("DDS: write on {} failed {} times", writer->get_topic()->get_name(), attempts);
  return false;
}

}  // namespace copo::dds
