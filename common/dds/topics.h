#pragma once
// Topic names shared by actors and the learner (one partition per run id separates runs).
namespace copo::dds {
inline constexpr const char* kFragmentTopic = "copo_fragments";   // actors -> learner, stream
inline constexpr const char* kPolicyTopic = "copo_policy";        // learner -> actors, latest value
inline constexpr const char* kHeartbeatTopic = "copo_heartbeat";  // everyone, status
}  // namespace copo::dds
