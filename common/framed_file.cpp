#include "common/framed_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>

namespace copo {
namespace {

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

std::string frame(const FrameKind& kind, const std::string& payload) {
  if (payload.size() > 0xFFFFFFFFULL)
    throw FramedFileError(std::string(kind.noun) + " larger than 4 GB");
  std::string file(kind.magic, 8);
  put_u32(file, kind.version);
  put_u32(file, static_cast<uint32_t>(payload.size()));
  file += payload;
  put_u64(file, fnv1a64(payload));
  return file;
}

bool has_magic(const FrameKind& kind, const std::string& file) {
  return file.size() >= 8 && std::memcmp(file.data(), kind.magic, 8) == 0;
}

std::string unframe(const FrameKind& kind, const std::string& file, const std::string& name) {
  const std::string noun = kind.noun;
  if (file.size() < 24)
    throw FramedFileError(name + ": truncated " + noun + " (" + std::to_string(file.size()) +
                          " bytes)");
  if (!has_magic(kind, file)) throw FramedFileError(name + ": not a " + noun + " (bad magic)");
  const uint32_t version = get_u32(file, 8);
  if (version != kind.version)
    throw FramedFileError(name + ": " + noun + " format " + std::to_string(version) +
                          ", this build reads " + std::to_string(kind.version));
  const uint32_t length = get_u32(file, 12);
  if (file.size() != 16 + static_cast<size_t>(length) + 8)
    throw FramedFileError(name + ": truncated or padded " + noun + " (payload length " +
                          std::to_string(length) + ", file " + std::to_string(file.size()) +
                          " bytes)");
  std::string payload = file.substr(16, length);
  if (get_u64(file, 16 + length) != fnv1a64(payload))
    throw FramedFileError(name + ": checksum mismatch (the file is corrupt)");
  return payload;
}

void write_file_atomically(const std::string& path, const std::string& bytes) {
  const std::string tmp = path + ".tmp." + std::to_string(::getpid());
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (fd < 0) throw FramedFileError(path + ": cannot create " + tmp + ": " + std::strerror(errno));
  size_t written = 0;
  while (written < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + written, bytes.size() - written);
    if (n <= 0) {
      const std::string why = std::strerror(errno);
      ::close(fd);
      ::unlink(tmp.c_str());
      throw FramedFileError(path + ": write failed: " + why);
    }
    written += static_cast<size_t>(n);
  }
  if (::fsync(fd) != 0 || ::close(fd) != 0) {
    ::unlink(tmp.c_str());
    throw FramedFileError(path + ": cannot flush the file to disk");
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    ::unlink(tmp.c_str());
    throw FramedFileError(path + ": cannot rename the new file into place: " + why);
  }
}

std::string read_whole_file(const std::string& path, const char* noun) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw FramedFileError(path + ": cannot open the " + noun);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace copo
