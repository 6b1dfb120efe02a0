#include "learner/checkpoint.h"

#include "common/framed_file.h"

namespace copo::learner {
namespace {

constexpr FrameKind kCheckpointFrame{"COPOCKPT", kCheckpointFormat, "checkpoint"};

}  // namespace

void write_checkpoint_file(const std::string& path, const proto::Checkpoint& ckpt) {
  std::string payload;
  if (!ckpt.SerializeToString(&payload))
    throw CheckpointError(path + ": cannot serialise the checkpoint");
  try {
    write_file_atomically(path, frame(kCheckpointFrame, payload));
  } catch (const FramedFileError& e) {
    throw CheckpointError(e.what());
  }
}

proto::Checkpoint read_checkpoint_file(const std::string& path) {
  try {
    return parse_checkpoint_bytes(read_whole_file(path, "checkpoint"), path);
  } catch (const FramedFileError& e) {
    throw CheckpointError(e.what());
  }
}

bool is_checkpoint_bytes(const std::string& file) { return has_magic(kCheckpointFrame, file); }

proto::Checkpoint parse_checkpoint_bytes(const std::string& file, const std::string& path) {
  std::string payload;
  try {
    payload = unframe(kCheckpointFrame, file, path);
  } catch (const FramedFileError& e) {
    throw CheckpointError(e.what());
  }
  proto::Checkpoint ckpt;
  if (!ckpt.ParseFromString(payload))
    throw CheckpointError(path + ": the checkpoint payload does not parse");
  if (ckpt.format_version() != kCheckpointFormat)
    throw CheckpointError(path + ": inconsistent format version");
  return ckpt;
}

}  // namespace copo::learner
