#include "learner/checkpoint.h"

#include <fcntl.h>
#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>

namespace copo::learner {
namespace {

constexpr char kMagic[8] = {'C', 'O', 'P', 'O', 'C', 'K', 'P', 'T'};

void put_u32(std::string& s, uint32_t v) {
  for (int i = 0; i < 4; ++i) s.push_back(static_cast<char>((v >> (8 * i)) & 0xFF));
}
void put_u64(std::string& s, uint64_t v) {
  for (int i = 0; i < 8; ++i) s.push_back(static_cast<char>((v >> (8 * i)) & 0xFF));
}
uint64_t get_u64(const std::string& s, size_t at) {
  uint64_t v = 0;
  for (int i = 7; i >= 0; --i) v = (v << 8) | static_cast<unsigned char>(s[at + i]);
  return v;
}
uint32_t get_u32(const std::string& s, size_t at) {
  uint32_t v = 0;
  for (int i = 3; i >= 0; --i) v = (v << 8) | static_cast<unsigned char>(s[at + i]);
  return v;
}

}  // namespace

uint64_t fnv1a64(const std::string& bytes) {
  uint64_t h = 0xcbf29ce484222325ULL;
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 0x100000001b3ULL;
  }
  return h;
}

void write_checkpoint_file(const std::string& path, const proto::Checkpoint& ckpt) {
  std::string payload;
  if (!ckpt.SerializeToString(&payload))
    throw CheckpointError(path + ": cannot serialise the checkpoint");
  std::string file(kMagic, 8);
  put_u32(file, kCheckpointFormat);
  put_u32(file, static_cast<uint32_t>(payload.size()));
  if (payload.size() > 0xFFFFFFFFULL) throw CheckpointError(path + ": checkpoint larger than 4 GB");
  file += payload;
  put_u64(file, fnv1a64(payload));
  const std::string tmp = path + ".tmp." + std::to_string(::getpid());
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (fd < 0) throw CheckpointError(path + ": cannot create " + tmp + ": " + std::strerror(errno));
  size_t written = 0;
  while (written < file.size()) {
    const ssize_t n = ::write(fd, file.data() + written, file.size() - written);
    if (n <= 0) {
      const std::string why = std::strerror(errno);
      ::close(fd);
      ::unlink(tmp.c_str());
      throw CheckpointError(path + ": write failed: " + why);
    }
    written += static_cast<size_t>(n);
  }
  if (::fsync(fd) != 0 || ::close(fd) != 0) {
    ::unlink(tmp.c_str());
    throw CheckpointError(path + ": cannot flush the checkpoint to disk");
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    ::unlink(tmp.c_str());
    throw CheckpointError(path + ": cannot rename the new checkpoint into place: " + why);
  }
}

proto::Checkpoint read_checkpoint_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw CheckpointError(path + ": cannot open the checkpoint");
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_checkpoint_bytes(ss.str(), path);
}

proto::Checkpoint parse_checkpoint_bytes(const std::string& file, const std::string& path) {
  if (file.size() < 24)
    throw CheckpointError(path + ": truncated checkpoint (" + std::to_string(file.size()) +
                          " bytes)");
  if (std::memcmp(file.data(), kMagic, 8) != 0)
    throw CheckpointError(path + ": not a checkpoint (bad magic)");
  const uint32_t version = get_u32(file, 8);
  if (version != kCheckpointFormat)
    throw CheckpointError(path + ": checkpoint format " + std::to_string(version) +
                          ", this build reads " + std::to_string(kCheckpointFormat));
  const uint32_t length = get_u32(file, 12);
  if (file.size() != 16 + static_cast<size_t>(length) + 8)
    throw CheckpointError(path + ": truncated or padded checkpoint (payload length " +
                          std::to_string(length) + ", file " + std::to_string(file.size()) +
                          " bytes)");
  const std::string payload = file.substr(16, length);
  if (get_u64(file, 16 + length) != fnv1a64(payload))
    throw CheckpointError(path + ": checksum mismatch (the file is corrupt)");
  proto::Checkpoint ckpt;
  if (!ckpt.ParseFromString(payload))
    throw CheckpointError(path + ": the checkpoint payload does not parse");
  if (ckpt.format_version() != kCheckpointFormat)
    throw CheckpointError(path + ": inconsistent format version");
  return ckpt;
}

}  // namespace copo::learner
