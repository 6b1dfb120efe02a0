#pragma once
// Settings written "key=value" (the --set flag of every tool), parsed against a protobuf
// message's descriptor. The proto is the one schema: a field added there is settable everywhere.
#include <google/protobuf/message.h>

#include <string>
#include <vector>

namespace copo {

// Sets one field of `root` from "key=value" and returns the field's full dotted path. `key` is a
// path from the root ("scene.reward.success_reward") or from one of `shorthands`, prefixes tried
// in turn ("scene." lets "lidar_range" stand for "scene.lidar_range"). Values: numbers,
// true / false, strings bare or in double quotes. Throws ConfigError naming the field: an unknown
// key lists the settable keys, a bad value says what was expected.
std::string set_field(google::protobuf::Message& root, const std::string& key_value,
                      const std::vector<std::string>& shorthands = {});

// Every settable key of a message type: its scalar fields as dotted paths, sections expanded.
std::vector<std::string> field_paths(const google::protobuf::Descriptor& type);

}  // namespace copo
