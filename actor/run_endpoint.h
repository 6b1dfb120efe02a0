#pragma once
// One participant of a run, as the actor and the learner both set it up: the DDS node in the
// run's partition, the heartbeat topic with this process's heartbeat publisher, and the peer
// monitor. The peer monitor is a listener and so is declared before the node (it must outlive
// it: the transport thread may deliver samples while the node shuts down); a user's own
// listeners must likewise be declared before its RunEndpoint.
#include <memory>
#include <string>

#include "actor/heartbeat.h"
#include "common/dds/dds_node.h"
#include "common/dds/topics.h"

namespace copo::learner {

class RunEndpoint {
 public:
  // `options.partition` is set to the run id; `incarnation` goes into every heartbeat.
  RunEndpoint(dds::DdsOptions options, const std::string& run_id, uint64_t config_digest,
              wire::Role role, long id, uint64_t incarnation);
  dds::DdsNode& node() { return *node_; }
  PeerMonitor& peers() { return peers_; }
  HeartbeatPublisher& heartbeat() { return *heartbeat_; }
  const dds::DdsOptions& options() const { return node_->options(); }

  // The fragment and policy topics of the run.
  eprosima::fastdds::dds::Topic* fragment_topic() { return fragments_; }
  eprosima::fastdds::dds::Topic* policy_topic() { return policies_; }

 private:
  PeerMonitor peers_;
  std::unique_ptr<dds::DdsNode> node_;
  std::unique_ptr<HeartbeatPublisher> heartbeat_;
  eprosima::fastdds::dds::Topic* fragments_ = nullptr;
  eprosima::fastdds::dds::Topic* policies_ = nullptr;
};

}  // namespace copo::learner
