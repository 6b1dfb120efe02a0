#pragma once
// Checkpoint files: the serialised proto::Checkpoint in a frame ("COPOCKPT", format version,
// length, FNV-1a checksum; common/framed_file.h), written atomically. Loading checks the frame
// before parsing, and the trainer checks every size.
#include <cstdint>
#include <stdexcept>
#include <string>

#include "common/framed_file.h"
#include "common/proto/checkpoint.pb.h"

namespace copo::learner {

class CheckpointError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

inline constexpr uint32_t kCheckpointFormat = 1;

using copo::fnv1a64;

// Throws CheckpointError naming the path when it cannot be written.
void write_checkpoint_file(const std::string& path, const proto::Checkpoint& ckpt);
// Throws CheckpointError naming the path and what is wrong (missing, truncated, bad magic,
// wrong version, checksum mismatch, unparsable).
proto::Checkpoint read_checkpoint_file(const std::string& path);
// The framed-file layer with its errors as CheckpointError (checkpoints and policy exports):
// the payload of `file` after the frame's checks, the framed payload written atomically, a file's
// bytes.
std::string checked_payload(const FrameKind& kind, const std::string& file,
                            const std::string& name);
void write_framed(const std::string& path, const FrameKind& kind, const std::string& payload);
std::string read_policy_file(const std::string& path, const char* noun);

// True when the bytes start with a checkpoint's magic.
bool is_checkpoint_bytes(const std::string& file);
// The same checks on a file's bytes; `name` goes into the messages.
proto::Checkpoint parse_checkpoint_bytes(const std::string& file, const std::string& name);

}  // namespace copo::learner
