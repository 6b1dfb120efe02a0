#pragma once
// Shared memory that fits its machine (containers default to a 64 MB /dev/shm, where three
// participants mapping 64 MB each died of SIGBUS) and that does not fill up with the files of
// killed processes.
#include <cstdint>
#include <string>

namespace copo::dds {

struct ShmCleanup {
  int segments = 0;    // participant segments (fastrtps_<16 hex>) of dead processes
  int ports = 0;       // ports (fastrtps_portN) nobody listens on
  uint64_t bytes = 0;  // freed
};

// Removes the Fast DDS files in `dir` whose owners are dead: a segment (the 64 MB files that
// fill /dev/shm) whose lock file (_el) nobody holds, the check `fastdds shm clean` makes. With
// `remove_ports` also ports whose locks nobody holds and port files without any lock; processes
// keep them (false), because a dead process's ports are what stops the next one from taking its
// participant id (the Fast DDS 2.9.1 reuse race, dds_node.h). Files younger than `min_age_s`
// are left alone: a process that is starting may not hold its lock yet. Never touches a file
// whose lock is held.
// `ports_of_domain` >= 0 limits the ports removed to that DDS domain's (7400 + 250 d and the
// 250 above): a test that killed its processes cleans up after itself without touching the
// ports that guard another domain's participant ids.
ShmCleanup remove_dead_shm_files(const std::string& dir = "/dev/shm", double min_age_s = 10.0,
                                 bool remove_ports = false, int ports_of_domain = -1);

struct ShmChoice {
  bool use = false;  // false: shared memory off (UDP only)
  uint32_t segment_bytes = 0;
  uint64_t free_bytes = 0, total_bytes = 0;
  std::string reason;  // why it is off, or smaller than wanted (empty: as wanted)
};

// The segment this process may map: `wanted`, or a quarter of what is free in `dir` (so that the
// processes after it fit too), but at least `floor` bytes; below that, or when `dir` is missing
// or read-only, shared memory is off.
ShmChoice choose_shm_segment(const std::string& dir = "/dev/shm", uint32_t wanted = 64u << 20,
                             uint32_t floor = 4u << 20);

// Held by a process while it chooses its participant id and creates its participant. The id is
// chosen by which ports have files in /dev/shm (first_unused_participant_id), and those files
// appear only once the participant has opened its ports: processes started together all chose
// id 0 (a churn test's learner and three actors, within 20 ms), and Fast DDS then moved each
// one's ports up one at a time, no longer in pairs. An flock on the directory itself: no file
// is made, and the kernel drops the lock of a process that dies. After `timeout_s` it gives up
// (held() is false) rather than wait forever behind a stopped process.
class ShmDirLock {
 public:
  explicit ShmDirLock(const std::string& dir = "/dev/shm", double timeout_s = 10.0);
  ~ShmDirLock();
  ShmDirLock(const ShmDirLock&) = delete;
  ShmDirLock& operator=(const ShmDirLock&) = delete;
  bool held() const { return held_; }

 private:
  int fd_ = -1;
  bool held_ = false;
};

}  // namespace copo::dds
