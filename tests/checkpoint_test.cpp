#include "learner/checkpoint.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <vector>

#include "learner/local_trainer.h"
#include "learner/snapshots.h"
#include "train_test_config.h"

namespace copo::learner {
namespace {

TrainConfig tiny(const std::string& scene = "intersection") {
  TrainConfig c = test::small_train_config(scene, 4, 60);
  c.minibatch = 64;
  c.sgd_epochs = 1;
  return c;
}

std::string temp_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("copo_ckpt_test_" + name)).string();
}

TEST(Checkpoint, RoundTripIsBitExactAndTrainingContinuesIdentically) {
  LocalTrainer a(tiny());
  a.train_iteration();
  a.train_iteration();
  const std::string path = temp_path("roundtrip");
  write_checkpoint_file(path, a.checkpoint());
  LocalTrainer b(tiny());
  b.restore(read_checkpoint_file(path));
  EXPECT_EQ(b.checkpoint().SerializeAsString(), a.checkpoint().SerializeAsString());
  EXPECT_EQ(b.iteration(), 2);
  EXPECT_EQ(b.env_steps(), 120);
  // Both resume the same way: the next iteration starts a new episode with the same seed.
  LocalTrainer c(tiny());
  c.restore(read_checkpoint_file(path));
  b.train_iteration();
  c.train_iteration();
  EXPECT_EQ(b.checkpoint().SerializeAsString(), c.checkpoint().SerializeAsString());
  std::filesystem::remove(path);
}

TEST(Checkpoint, CorruptFilesAreRejectedWithAReason) {
  LocalTrainer a(tiny());
  a.train_iteration();
  const std::string path = temp_path("corrupt");
  write_checkpoint_file(path, a.checkpoint());
  std::string bytes;
  {
    std::ifstream in(path, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), {});
  }
  auto expect_error = [&](const std::string& content, const std::string& reason) {
    {
      std::ofstream out(path, std::ios::binary | std::ios::trunc);
      out << content;
    }
    try {
      read_checkpoint_file(path);
      FAIL() << "accepted: " << reason;
    } catch (const CheckpointError& e) {
      EXPECT_NE(std::string(e.what()).find(reason), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    }
  };
  std::string flipped = bytes;
  flipped[bytes.size() / 2] ^= 0x5A;
  expect_error(flipped, "checksum mismatch");
  expect_error(bytes.substr(0, bytes.size() - 100), "truncated");
  expect_error("XXXXXXXX" + bytes.substr(8), "bad magic");
  expect_error("", "truncated");
  std::filesystem::remove(path);
  EXPECT_THROW(read_checkpoint_file(path), CheckpointError);
}

TEST(Checkpoint, MismatchedCheckpointIsRefusedWithoutChangingTheTrainer) {
  LocalTrainer other(tiny("roundabout"));
  other.train_iteration();
  LocalTrainer t(tiny());
  const std::string before = t.checkpoint().SerializeAsString();
  EXPECT_THROW(t.restore(other.checkpoint()), CheckpointError);
  TrainConfig wide = tiny();
  wide.hidden = 32;
  LocalTrainer w(wide);
  EXPECT_THROW(t.restore(w.checkpoint()), CheckpointError);
  EXPECT_EQ(t.checkpoint().SerializeAsString(), before);
}

TEST(Checkpoint, WriteIsAtomic) {
  LocalTrainer a(tiny());
  const std::string path = temp_path("atomic");
  write_checkpoint_file(path, a.checkpoint());
  // A directory in the way of the rename: the old file stays intact and no temp file remains.
  const std::string blocked = temp_path("atomic_dir");
  std::filesystem::create_directories(blocked + "/x");
  EXPECT_THROW(write_checkpoint_file(blocked, a.checkpoint()), CheckpointError);
  EXPECT_NO_THROW(read_checkpoint_file(path));
  for (const auto& e : std::filesystem::directory_iterator(std::filesystem::temp_directory_path()))
    EXPECT_EQ(e.path().filename().string().find("copo_ckpt_test_atomic_dir.tmp"),
              std::string::npos);
  std::filesystem::remove_all(blocked);
  std::filesystem::remove(path);
}

TEST(Snapshots, DueOncePerCrossedMultipleAndNamesSortByEnvSteps) {
  const SnapshotSchedule off{0}, every{100000};
  EXPECT_FALSE(off.due(99000, 101000));
  EXPECT_FALSE(every.due(0, 99999));
  EXPECT_TRUE(every.due(99999, 100000));
  EXPECT_TRUE(every.due(99000, 101024));
  EXPECT_FALSE(every.due(100000, 101024));  // already taken at 100000
  EXPECT_TRUE(every.due(150000, 350000));   // two multiples crossed, one snapshot
  EXPECT_FALSE(every.due(200000, 200000));
  // Batches of 1024 env steps from 0 to 1 M: one snapshot per 100 k, ten in all.
  int taken = 0;
  for (long s = 0; s < 1000448; s += 1024) taken += every.due(s, s + 1024);
  EXPECT_EQ(taken, 10);
  EXPECT_EQ(snapshot_path("runs/a", 200704), "runs/a/snapshots/checkpoint_000200704.bin");
  EXPECT_LT(snapshot_path("r", 99840), snapshot_path("r", 1000448));
}

TEST(Snapshots, WrittenWhenDueAndReadableAsCheckpoints) {
  LocalTrainer t(tiny());  // 60 env steps per batch
  const std::string dir = temp_path("snapshots_run");
  std::filesystem::remove_all(dir);
  const SnapshotSchedule every{100};
  std::vector<long> written;
  for (int i = 0; i < 4; ++i) {
    const long before = t.env_steps();
    t.train_iteration();
    if (write_snapshot_if_due(every, dir, before, t)) written.push_back(t.env_steps());
  }
  ASSERT_EQ(written, (std::vector<long>{120, 240}));
  for (long steps : written) {
    LocalTrainer u(tiny());
    u.restore(read_checkpoint_file(snapshot_path(dir, steps)));
    EXPECT_EQ(u.env_steps(), steps);
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace copo::learner
