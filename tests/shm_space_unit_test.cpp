// The shared-memory checks on plain directories: the segment choice, and which Fast DDS files of
// dead processes are removed (the live, locked and young ones stay). tests/shm_space_test.sh runs
// the same against real participants in a private tmpfs.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/file.h>
#include <sys/wait.h>
#include <unistd.h>
#include <utime.h>

#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>

#include "common/dds/shm_space.h"

namespace copo::dds {
namespace {

namespace fs = std::filesystem;

struct TempDir {
  fs::path path = fs::temp_directory_path() / ("copo_shm_test_" + std::to_string(::getpid()));
  TempDir() { fs::create_directories(path); }
  ~TempDir() { fs::remove_all(path); }
  void file(const std::string& name, bool old = true, size_t bytes = 100) const {
    std::ofstream(path / name) << std::string(bytes, 'x');
    if (old) {
      const utimbuf t{::time(nullptr) - 3600, ::time(nullptr) - 3600};
      ::utime((path / name).c_str(), &t);
    }
  }
  bool has(const std::string& name) const { return fs::exists(path / name); }
};

TEST(ShmSpace, TheSegmentFitsOrSharedMemoryIsOff) {
  const ShmChoice missing = choose_shm_segment("/nonexistent/shm");
  EXPECT_FALSE(missing.use);
  EXPECT_NE(missing.reason.find("does not exist"), std::string::npos) << missing.reason;
  TempDir d;
  const ShmChoice c = choose_shm_segment(d.path.string(), 64u << 20, 4u << 20);
  ASSERT_GT(c.free_bytes, 0u);
  if (c.free_bytes >= (256ull << 20)) {
    EXPECT_TRUE(c.use);
    EXPECT_EQ(c.segment_bytes, 64u << 20);
    EXPECT_TRUE(c.reason.empty());
  }
  // Asking for more than a quarter of what is free gives a quarter, in whole MB.
  const uint32_t huge = 0xF0000000u;
  const ShmChoice q = choose_shm_segment(d.path.string(), huge, 1u << 20);
  if (q.free_bytes / 4 < huge) {
    ASSERT_TRUE(q.use);
    EXPECT_LE(q.segment_bytes, q.free_bytes / 4);
    EXPECT_EQ(q.segment_bytes % (1u << 20), 0u);
    EXPECT_FALSE(q.reason.empty());
  }
  // A floor above a quarter of the free space: off, with the figures.
  const ShmChoice off = choose_shm_segment(d.path.string(), huge, huge);
  if (off.free_bytes / 4 < huge) {
    EXPECT_FALSE(off.use);
    EXPECT_NE(off.reason.find("MB free of"), std::string::npos) << off.reason;
  }
}

TEST(ShmSpace, OnlyTheFilesOfDeadOwnersAreRemoved) {
  TempDir d;
  d.file("fastrtps_0123456789abcdef", true, 4096);  // a segment whose owner died
  d.file("fastrtps_0123456789abcdef_el");
  d.file("fastrtps_fedcba9876543210", true, 4096);  // a live one: its lock is held
  d.file("fastrtps_fedcba9876543210_el");
  d.file("fastrtps_port7411");  // a port nobody listens on
  d.file("sem.fastrtps_port7411_mutex");
  d.file("fastrtps_port7413");  // a listened port (shared lock held)
  d.file("fastrtps_port7413_sl");
  d.file("fastrtps_port7415", false);          // a port just created: its listener may be starting
  d.file("fastrtps_aaaaaaaaaaaaaaaa", false);  // a young segment, unlocked
  d.file("fastrtps_aaaaaaaaaaaaaaaa_el", false);
  d.file("unrelated_file");
  const int live = ::open((d.path / "fastrtps_fedcba9876543210_el").c_str(), O_RDWR);
  const int listener = ::open((d.path / "fastrtps_port7413_sl").c_str(), O_RDWR);
  ASSERT_EQ(::flock(live, LOCK_EX), 0);
  ASSERT_EQ(::flock(listener, LOCK_SH), 0);
  // By default ports stay (they reserve the participant ids of dead processes).
  const ShmCleanup segments_only = remove_dead_shm_files(d.path.string(), 10.0);
  EXPECT_EQ(segments_only.segments, 1);
  EXPECT_EQ(segments_only.ports, 0);
  EXPECT_TRUE(d.has("fastrtps_port7411"));
  EXPECT_FALSE(d.has("fastrtps_0123456789abcdef"));
  const ShmCleanup c = remove_dead_shm_files(d.path.string(), 10.0, true);
  EXPECT_EQ(c.segments, 0);
  EXPECT_EQ(c.ports, 1);
  EXPECT_GE(segments_only.bytes, 4096u);
  EXPECT_FALSE(d.has("fastrtps_0123456789abcdef"));
  EXPECT_FALSE(d.has("fastrtps_0123456789abcdef_el"));
  EXPECT_FALSE(d.has("fastrtps_port7411"));
  EXPECT_FALSE(d.has("sem.fastrtps_port7411_mutex"));
  for (const char* kept :
       {"fastrtps_fedcba9876543210", "fastrtps_fedcba9876543210_el", "fastrtps_port7413",
        "fastrtps_port7413_sl", "fastrtps_port7415", "fastrtps_aaaaaaaaaaaaaaaa",
        "fastrtps_aaaaaaaaaaaaaaaa_el", "unrelated_file"})
    EXPECT_TRUE(d.has(kept)) << kept;
  ::close(live);
  ::close(listener);
  // With the locks released, the formerly live ones are dead too.
  const ShmCleanup after = remove_dead_shm_files(d.path.string(), 10.0, true);
  EXPECT_EQ(after.segments, 1);
  EXPECT_EQ(after.ports, 1);
  EXPECT_FALSE(d.has("fastrtps_fedcba9876543210"));
}

TEST(ShmSpace, PortsOfOneDomainOnly) {
  TempDir d;
  d.file("fastrtps_port7411");  // domain 0 (7400..7649)
  d.file("fastrtps_port7649");  // domain 0, its last port
  d.file("fastrtps_port7650");  // domain 1
  d.file("fastrtps_port7661_sl");
  d.file("fastrtps_port7661");  // domain 1, lock file unheld
  d.file("fastrtps_portx");     // not a port number: left alone
  const ShmCleanup c = remove_dead_shm_files(d.path.string(), 0.0, true, 1);
  EXPECT_EQ(c.ports, 2);
  EXPECT_TRUE(d.has("fastrtps_port7411"));
  EXPECT_TRUE(d.has("fastrtps_port7649"));
  EXPECT_FALSE(d.has("fastrtps_port7650"));
  EXPECT_FALSE(d.has("fastrtps_port7661"));
  EXPECT_FALSE(d.has("fastrtps_port7661_sl"));
  EXPECT_TRUE(d.has("fastrtps_portx"));
}

// One process at a time chooses its participant id: the lock excludes a second holder (in this
// process or another), is released with its holder, even one killed with -9, and makes no file.
TEST(ShmSpace, TheDirectoryLockExcludesAndDiesWithItsHolder) {
  TempDir d;
  {
    ShmDirLock first(d.path.string());
    ASSERT_TRUE(first.held());
    const auto t0 = std::chrono::steady_clock::now();
    ShmDirLock second(d.path.string(), 0.2);
    EXPECT_FALSE(second.held());
    EXPECT_GE(std::chrono::steady_clock::now() - t0, std::chrono::milliseconds(200));
  }
  EXPECT_TRUE(ShmDirLock(d.path.string(), 0.0).held());
  EXPECT_TRUE(fs::is_empty(d.path));
  EXPECT_FALSE(ShmDirLock("/nonexistent/shm", 0.0).held());

  int ready[2];
  ASSERT_EQ(::pipe(ready), 0);
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    ShmDirLock held(d.path.string());
    const char c = held.held() ? 'y' : 'n';
    (void)!::write(ready[1], &c, 1);
    ::pause();
    ::_exit(0);
  }
  char c = 0;
  ASSERT_EQ(::read(ready[0], &c, 1), 1);
  EXPECT_EQ(c, 'y');
  EXPECT_FALSE(ShmDirLock(d.path.string(), 0.1).held());  // the child holds it
  ::kill(child, SIGKILL);
  ::waitpid(child, nullptr, 0);
  EXPECT_TRUE(ShmDirLock(d.path.string(), 1.0).held());
  ::close(ready[0]);
  ::close(ready[1]);
}

}  // namespace
}  // namespace copo::dds
