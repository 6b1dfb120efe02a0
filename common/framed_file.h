#pragma once
// Files of a serialised payload behind a small frame: an 8-byte magic naming the kind, a format
// version, the payload length, the payload, and a 64-bit FNV-1a checksum. Written atomically:
// to a temporary file in the same directory, flushed and fsync'ed, then renamed over the target,
// so a crash mid-write never replaces the previous file. Checkpoints and policy exports use it.
#include <cstdint>
#include <stdexcept>
#include <string>

namespace copo {

class FramedFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

uint64_t fnv1a64(const std::string& bytes);

struct FrameKind {
  const char* magic;  // 8 characters
  uint32_t version;
  const char* noun;  // "checkpoint" in the messages
};

std::string frame(const FrameKind& kind, const std::string& payload);
// The payload of `file`, after checking the magic, the version, the length and the checksum;
// throws FramedFileError naming `name` and what is wrong.
std::string unframe(const FrameKind& kind, const std::string& file, const std::string& name);
// True when `file` starts with the kind's magic.
bool has_magic(const FrameKind& kind, const std::string& file);

// Throws FramedFileError naming the path when it cannot be written; nothing is replaced then.
void write_file_atomically(const std::string& path, const std::string& bytes);
// Throws FramedFileError naming the path when it cannot be read.
std::string read_whole_file(const std::string& path, const char* noun);

}  // namespace copo
