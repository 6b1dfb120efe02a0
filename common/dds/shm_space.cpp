#include "common/dds/shm_space.h"

#include <dirent.h>
#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <sys/statvfs.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <ctime>
#include <set>
#include <thread>
#include <vector>

namespace copo::dds {
namespace {

bool starts_with(const std::string& s, const std::string& p) { return s.rfind(p, 0) == 0; }
bool ends_with(const std::string& s, const std::string& p) {
  return s.size() >= p.size() && s.compare(s.size() - p.size(), p.size(), p) == 0;
}

// Size in bytes, or -1 when the file is younger than min_age_s (or gone).
long long old_file_size(const std::string& path, double min_age_s) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return -1;
  if (std::difftime(std::time(nullptr), st.st_mtime) < min_age_s) return -1;
  return st.st_size;
}

// Whether somebody holds a lock on `path`: we can take it exclusively only if nobody does.
bool lock_held(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDWR | O_CLOEXEC);
  if (fd < 0) return true;  // cannot tell: treat as in use
  const bool held = ::flock(fd, LOCK_EX | LOCK_NB) != 0;
  if (!held) ::flock(fd, LOCK_UN);
  ::close(fd);
  return held;
}

uint64_t remove_file(const std::string& path) {
  struct stat st {};
  const uint64_t size = ::stat(path.c_str(), &st) == 0 ? static_cast<uint64_t>(st.st_size) : 0;
  return ::unlink(path.c_str()) == 0 ? size : 0;
}

}  // namespace

ShmCleanup remove_dead_shm_files(const std::string& dir, double min_age_s, bool remove_ports,
                                 int ports_of_domain) {
  ShmCleanup out;
  DIR* d = ::opendir(dir.c_str());
  if (!d) return out;
  std::set<std::string> names;
  while (const dirent* e = ::readdir(d)) names.insert(e->d_name);
  ::closedir(d);
  const std::string p = dir + "/";
  for (const std::string& name : names) {
    if (!starts_with(name, "fastrtps_")) continue;
    const bool lock_file = ends_with(name, "_el") || ends_with(name, "_sl");
    const std::string base = lock_file ? name.substr(0, name.size() - 3) : name;
    const bool port = starts_with(base, "fastrtps_port");
    // Ports stay: a dead process's port files are how the next process knows not to take its
    // participant id, whose reuse Fast DDS 2.9.1 gets wrong (dds_node.h). They are 52 KB each.
    if (port && !remove_ports) continue;
    if (port && ports_of_domain >= 0) {
      const std::string digits = base.substr(std::string("fastrtps_port").size());
      if (digits.empty() || digits.find_first_not_of("0123456789") != std::string::npos) continue;
      const long n = std::stol(digits), first = 7400 + 250L * ports_of_domain;
      if (n < first || n >= first + 250) continue;
    }
    if (lock_file) {
      // A lock file: its segment or port is dead when nobody holds any of its locks.
      if (old_file_size(p + name, min_age_s) < 0) continue;
      if (lock_held(p + base + "_el") && names.count(base + "_el")) continue;
      if (lock_held(p + base + "_sl") && names.count(base + "_sl")) continue;
      if (names.count(base) == 0 && ::access((p + base).c_str(), F_OK) != 0) {
        out.bytes += remove_file(p + name);  // a lock file without its segment
        continue;
      }
    } else {
      // A segment or port: handled through its lock file when it has one.
      if (names.count(name + "_el") || names.count(name + "_sl")) continue;
      if (!port) continue;  // a segment without a lock file: not ours to judge
      if (old_file_size(p + name, min_age_s) < 0) continue;
    }
    if (::access((p + base).c_str(), F_OK) != 0) continue;  // already removed
    out.bytes += remove_file(p + base);
    out.bytes += remove_file(p + base + "_el");
    out.bytes += remove_file(p + base + "_sl");
    if (port) {
      out.bytes += remove_file(p + "sem." + base + "_mutex");
      ++out.ports;
    } else {
      ++out.segments;
    }
  }
  return out;
}

ShmChoice choose_shm_segment(const std::string& dir, uint32_t wanted, uint32_t floor) {
  ShmChoice c;
  struct statvfs vfs {};
  if (::statvfs(dir.c_str(), &vfs) != 0) {
    c.reason = dir + " does not exist";
    return c;
  }
  c.free_bytes = static_cast<uint64_t>(vfs.f_bavail) * vfs.f_frsize;
  c.total_bytes = static_cast<uint64_t>(vfs.f_blocks) * vfs.f_frsize;
  if ((vfs.f_flag & ST_RDONLY) || ::access(dir.c_str(), W_OK) != 0) {
    c.reason = dir + " is read-only";
    return c;
  }
  // A quarter of what is free (the ports' ring buffers need a little too), in whole MB.
  const uint64_t share = (c.free_bytes / 4) & ~((uint64_t{1} << 20) - 1);
  const uint64_t size = std::min<uint64_t>(wanted, share);
  if (size < floor) {
    c.reason = dir + " has " + std::to_string(c.free_bytes >> 20) + " MB free of " +
               std::to_string(c.total_bytes >> 20) + " MB, too little for a " +
               std::to_string(floor >> 20) + " MB segment";
    return c;
  }
  c.use = true;
  c.segment_bytes = static_cast<uint32_t>(size);
  if (size < wanted)
    c.reason = dir + " has " + std::to_string(c.free_bytes >> 20) + " MB free of " +
               std::to_string(c.total_bytes >> 20) + " MB";
  return c;
}

ShmDirLock::ShmDirLock(const std::string& dir, double timeout_s) {
  fd_ = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd_ < 0) return;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (!(held_ = ::flock(fd_, LOCK_EX | LOCK_NB) == 0) &&
         std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
}

ShmDirLock::~ShmDirLock() {
  if (fd_ < 0) return;
  if (held_) ::flock(fd_, LOCK_UN);
  ::close(fd_);
}

}  // namespace copo::dds
