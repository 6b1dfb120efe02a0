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
#include <stdexcept>
#include <string>
#include <vector>

namespace copo::dds {

enum class TopicKind { kStream, kLatest };

struct DdsOptions {
  int domain = 0;         // 0..101 (higher ids land in the ephemeral port range)
  std::string partition;  // the run id
  int stream_depth = 16;  // KEEP_ALL bound of stream topics
  bool shared_memory = true;
  bool udp = true;
};

class DdsError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Installs (once per process) a Fast DDS log consumer that forwards Warnings and Errors to
// spdlog, and sets Fast DDS's verbosity to Warning.
void route_fastdds_log_to_spdlog();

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

 private:
  DdsOptions options_;
  eprosima::fastdds::dds::DomainParticipant* participant_ = nullptr;
  eprosima::fastdds::dds::Publisher* publisher_ = nullptr;
  eprosima::fastdds::dds::Subscriber* subscriber_ = nullptr;
  std::vector<eprosima::fastdds::dds::Topic*> topics_;
};

// write() with the 2.9.1 lost-write workaround: an immediate retry succeeds. Returns false only
// when every attempt failed.
bool write_with_retry(eprosima::fastdds::dds::DataWriter* writer, void* sample, int attempts = 5);

// A reader that takes every sample into a bounded queue on the transport thread. It must outlive
// the DdsNode whose reader it listens to (declare it before the node).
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
        queue_.pop_front();  // bounded: the oldest sample is dropped and counted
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

  // Waits up to `timeout` for a sample; nullptr on time-out.
  std::unique_ptr<T> pop(std::chrono::milliseconds timeout) {
    std::unique_lock<std::mutex> lock(mu_);
    if (!cv_.wait_for(lock, timeout, [&] { return !queue_.empty(); })) return nullptr;
    auto s = std::move(queue_.front());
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

 private:
  size_t capacity_;
  mutable std::mutex mu_;
  std::condition_variable cv_;
  std::deque<std::unique_ptr<T>> queue_;
  long dropped_ = 0;
  int matched_ = 0;
};

}  // namespace copo::dds
