#pragma once
// One Fast DDS participant per process with the transport and QoS settings measured to work on
// Fast DDS 2.9.1 (shared/spec/runtime.md): shared memory with 64 MB segments and UDPv4 with 4 MB
// socket buffers, 50 ms heartbeats, a partition per run id so that two runs on one domain never
// mix, and Fast DDS's own log forwarded to spdlog at Warning. Typed writers and readers on top:
//  - stream topics (trajectory fragments): RELIABLE, KEEP_ALL bounded by `depth`, with the
//    write retry that works around the 2.9.1 bug where write() returns false after ~60 ms;
//  - latest-value topics (policy updates): RELIABLE, TRANSIENT_LOCAL, KEEP_LAST 1, so that a late
//    reader gets the newest sample.
// Readers take every sample on the transport thread and hand it to a queue; nothing is
// deserialised into training there.
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <memory>
#include <mutex>
#include <set>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace copo::dds {

// kStream: trajectory fragments; kLatest: the policy; kStatus: heartbeats (small, frequent,
// only the recent ones matter).
enum class TopicKind { kStream, kLatest, kStatus };

struct DdsOptions {
  int domain = 0;         // 0..101 (higher ids land in the ephemeral port range)
  std::string partition;  // the run id
  int stream_depth = 16;  // KEEP_ALL bound of stream topics
  bool shared_memory = true;
  bool udp = true;
  // Discovery without multicast (several hosts): a Fast DDS discovery server "IP:PORT" (server
  // id 0, as `fastdds discovery -i 0` starts it), or static peers "IP" / "IP:PORT" (metatraffic
  // unicast; without a port the domain's well-known ports of the first participants are tried).
  std::string discovery_server;
  std::vector<std::string> peers;
  // The one network interface UDP binds to and announces: an IPv4 address of this host, "any"
  // (every interface, multicast discovery on the LAN), or empty: loopback (127.0.0.1) when no
  // discovery server and no peers are given (a single-host run is closed to the network),
  // else any. See bound_interface().
  std::string interface_address;
  // Participant QoS from an XML profile (deploy/dds/copo_profiles.xml) instead of the built-in
  // settings; the options above still apply on top.
  std::string profile_file;
  std::string profile_name = "copo_participant";
  // DDS Security: the directory deploy/security/make_certs.sh wrote, and this process's role
  // there (learner | actor | monitor | bench). Authentication (PKI-DH), access control by the
  // signed permissions of the role, AES-GCM encryption. Empty directory: no security.
  std::string secure_dir;
  std::string secure_role;
};

// Parses "a.b.c.d[:port]"; throws DdsError naming `what` when malformed.
void parse_ipv4_endpoint(const std::string& text, const std::string& what, std::string* ip,
                         int* port);

class DdsError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The address UDP is restricted to under `o`: "127.0.0.1", another IPv4 address, or "" for
// every interface. Throws DdsError naming --interface when it is neither an address nor "any".
std::string bound_interface(const DdsOptions& o);

// Installs (once per process) a Fast DDS log consumer that forwards Warnings and Errors to
// spdlog, and sets Fast DDS's verbosity to Warning. Known-harmless floods are demoted to debug
// (or, for "DATA_FRAG from unknown writer", shown at the 1st, 10th, 100th, ... occurrence).
void route_fastdds_log_to_spdlog();
bool is_power_of_ten(long n);  // 1, 10, 100, ...: when a repeated message is shown

// Why a participant never reuses the ports of a killed one: Fast DDS 2.9.1 picks the first
// participant id whose ports open, and opens the shared-memory port of a process killed with
// -9 by "resetting the zombie". Peers that still hold the old port race with that reset (their
// own recovery can remove the port the newcomer listens on), and then nothing they send reaches
// it, ever: a learner restarted after kill -9 was never heard by the waiting actors (CI, under
// load). Every port ever listened on or written to leaves a file /dev/shm/<shm_dir_prefix>port<N>
// until `fastdds shm clean` or a reboot, so the first id in 0..max_id-1 whose metatraffic and
// user unicast ports have no such file is one that no live or dead participant used (ids in
// `skip`, those of this process's other nodes, are passed over too: a UDP-only node leaves no
// file). Returns -1 when every id is marked (leave the choice to Fast DDS).
int first_unused_participant_id(int domain, int max_id = 64,
                                const std::string& shm_dir_prefix = "/dev/shm/fastrtps_",
                                const std::set<int>& skip = {});

class DdsNode {
 public:
  explicit DdsNode(const DdsOptions& options);
  ~DdsNode();
  DdsNode(const DdsNode&) = delete;
  DdsNode& operator=(const DdsNode&) = delete;

  // Registers `type` (once per type name) and returns the topic.
  eprosima::fastdds::dds::Topic* topic(const std::string& name,
                                       eprosima::fastdds::dds::TypeSupport type);
  eprosima::fastdds::dds::DataWriter* create_writer(eprosima::fastdds::dds::Topic* t,
                                                    TopicKind kind);
  eprosima::fastdds::dds::DataReader* create_reader(
      eprosima::fastdds::dds::Topic* t, TopicKind kind,
      eprosima::fastdds::dds::DataReaderListener* listener);
  const DdsOptions& options() const { return options_; }
  // The RTPS participant id this node took (see first_unused_participant_id).
  int participant_id() const { return participant_id_; }

 private:
  DdsOptions options_;
  int participant_id_ = -1;
  eprosima::fastdds::dds::DomainParticipant* participant_ = nullptr;
  eprosima::fastdds::dds::Publisher* publisher_ = nullptr;
  eprosima::fastdds::dds::Subscriber* subscriber_ = nullptr;
  std::vector<eprosima::fastdds::dds::Topic*> topics_;
};

// write() with the 2.9.1 lost-write workaround: an immediate retry succeeds. Returns false only
// when every attempt failed.
bool write_with_retry(eprosima::fastdds::dds::DataWriter* writer, void* sample, int attempts = 5);

// Repeats write() until it succeeds or `keep_trying()` returns false: back-pressure for stream
// writers (a full RELIABLE KEEP_ALL history blocks write() up to max_blocking_time, then it
// returns false), and the 2.9.1 lost-write workaround. Returns whether the sample was written.
template <typename Pred>
bool write_blocking(eprosima::fastdds::dds::DataWriter* writer, void* sample, Pred keep_trying) {
  while (true) {
    if (writer->write(sample)) return true;
    if (!keep_trying()) return false;
  }
}

// A reader that takes every sample into a bounded queue on the transport thread; when the queue
// is full the oldest sample is dropped and counted (dropped()). Why not leave samples in the DDS
// reader for back-pressure: with Fast DDS 2.9.1 a reliable KEEP_ALL stream whose reader history
// has filled stalls for good once it is drained (writer full of unacknowledged samples, reader
// empty; tests/dds_loopback_test.cpp FullQueueDropsCountedAndNeverStalls). Flow control is
// the actors' sending credit (actor/send_credit.h), so an honest run never fills the queue.
// It must outlive the DdsNode whose reader it listens to (declare it before the node).
template <typename T>
class QueueReader : public eprosima::fastdds::dds::DataReaderListener {
 public:
  explicit QueueReader(size_t capacity) : capacity_(capacity) {}

  void on_data_available(eprosima::fastdds::dds::DataReader* reader) override {
    eprosima::fastdds::dds::SampleInfo info;
    while (true) {
      auto sample = std::make_unique<T>();
      if (reader->take_next_sample(sample.get(), &info) != ReturnCode_t::RETCODE_OK) break;
      if (!info.valid_data) continue;
      std::lock_guard<std::mutex> lock(mu_);
      if (queue_.size() >= capacity_) {
        queue_.pop_front();
        ++dropped_;
      }
      queue_.push_back(std::move(sample));
      cv_.notify_one();
    }
  }
  void on_subscription_matched(
      eprosima::fastdds::dds::DataReader*,
      const eprosima::fastdds::dds::SubscriptionMatchedStatus& status) override {
    std::lock_guard<std::mutex> lock(mu_);
    matched_ = status.current_count;
  }

  // Waits up to `timeout` for a sample; nullptr on time-out. Never touches the DDS reader (a take
  // here would wait for the reader's lock, which Fast DDS holds while calling the listener).
  std::unique_ptr<T> pop(std::chrono::milliseconds timeout) {
    std::unique_lock<std::mutex> lock(mu_);
    if (!cv_.wait_for(lock, timeout, [&] { return !queue_.empty(); })) return nullptr;
    std::unique_ptr<T> s = std::move(queue_.front());
    queue_.pop_front();
    return s;
  }
  long dropped() const {
    std::lock_guard<std::mutex> lock(mu_);
    return dropped_;
  }
  int matched() const {
    std::lock_guard<std::mutex> lock(mu_);
    return matched_;
  }
  size_t size() const {
    std::lock_guard<std::mutex> lock(mu_);
    return queue_.size();
  }

 private:
  size_t capacity_;
  mutable std::mutex mu_;
  std::condition_variable cv_;
  std::deque<std::unique_ptr<T>> queue_;
  long dropped_ = 0;
  int matched_ = 0;
};

}  // namespace copo::dds
