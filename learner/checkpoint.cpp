#include "learner/checkpoint.h"

#include "common/framed_file.h"

namespace copo::learner {
namespace {

constexpr FrameKind kCheckpointFrame{"COPOCKPT", kCheckpointFormat, "checkpoint"};

}  // namespace

std::string checked_payload(const FrameKind& kind, const std::string& file,
                            const std::string& name) {
  try {
    return unframe(kind, file, name);
  } catch (const FramedFileError& e) {
    throw CheckpointError(e.what());
  }
}

void write_framed(const std::string& path, const FrameKind& kind, const std::string& payload) {
  try {
    write_file_atomically(path, frame(kind, payload));
  } catch (const FramedFileError& e) {
    throw CheckpointError(e.what());
  }
}

std::string read_policy_file(const std::string& path, const char* noun) {
  try {
    return read_whole_file(path, noun);
  } catch (const FramedFileError& e) {
    throw CheckpointError(e.what());
  }
}

void write_checkpoint_file(const std::string& path, const proto::Checkpoint& ckpt) {
  std::string payload;
  if (!ckpt.SerializeToString(&payload))
    throw CheckpointError(path + ": cannot serialise the checkpoint");
  write_framed(path, kCheckpointFrame, payload);
}

proto::Checkpoint read_checkpoint_file(const std::string& path) {
  return parse_checkpoint_bytes(read_policy_file(path, "checkpoint"), path);
}

bool is_checkpoint_bytes(const std::string& file) { return has_magic(kCheckpointFrame, file); }

proto::Checkpoint parse_checkpoint_bytes(const std::string& file, const std::string& path) {
  const std::string payload = checked_payload(kCheckpointFrame, file, path);
  proto::Checkpoint ckpt;
  if (!ckpt.ParseFromString(payload))
    throw CheckpointError(path + ": the checkpoint payload does not parse");
  if (ckpt.format_version() != kCheckpointFormat)
    throw CheckpointError(path + ": inconsistent format version");
  return ckpt;
}

}  // namespace copo::learner
