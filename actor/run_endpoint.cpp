#include "actor/run_endpoint.h"

#include "idl/copoPubSubTypes.h"

namespace copo::learner {

using eprosima::fastdds::dds::TypeSupport;

RunEndpoint::RunEndpoint(dds::DdsOptions o, const std::string& run_id, uint64_t digest,
                         wire::Role role, long id, uint64_t incarnation)
    : peers_(run_id, digest) {
  o.partition = run_id;
  node_ = std::make_unique<dds::DdsNode>(o);
  auto* topic = node_->topic(dds::kHeartbeatTopic, TypeSupport(new wire::HeartbeatPubSubType()));
  node_->create_reader(topic, dds::TopicKind::kStatus, &peers_);
  wire::Heartbeat me;
  me.run_id(run_id);
  me.role(role);
  me.id(id);
  me.config_digest(digest);
  me.incarnation(incarnation);
  heartbeat_ = std::make_unique<HeartbeatPublisher>(
      node_->create_writer(topic, dds::TopicKind::kStatus), me);
  fragments_ =
      node_->topic(dds::kFragmentTopic, TypeSupport(new wire::TrajectoryFragmentPubSubType()));
  policies_ = node_->topic(dds::kPolicyTopic, TypeSupport(new wire::PolicyUpdatePubSubType()));
}

}  // namespace copo::learner
