#pragma once
// Checkpoint files: a 16-byte header ("COPOCKPT", format version, payload length) and a 64-bit
// FNV-1a checksum after the serialised proto::Checkpoint payload. Written atomically: to a
// temporary file in the same directory, flushed and fsync'ed, then renamed over the target, so a
// crash mid-write never replaces the previous checkpoint. Loading checks the magic, the
// version, the length and the checksum before parsing, and every size against the trainer.
#include <cstdint>
#include <stdexcept>
#include <string>

#include "common/proto/checkpoint.pb.h"

namespace copo::learner {

class CheckpointError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

inline constexpr uint32_t kCheckpointFormat = 1;

uint64_t fnv1a64(const std::string& bytes);

// Throws CheckpointError naming the path when it cannot be written.
void write_checkpoint_file(const std::string& path, const proto::Checkpoint& ckpt);
// Throws CheckpointError naming the path and what is wrong (missing, truncated, bad magic,
// wrong version, checksum mismatch, unparsable).
proto::Checkpoint read_checkpoint_file(const std::string& path);
// The same checks on a file's bytes; `name` goes into the messages.
proto::Checkpoint parse_checkpoint_bytes(const std::string& file, const std::string& name);

}  // namespace copo::learner
