#include "learner/checkpoint.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "learner/copo_trainer.h"

namespace copo::learner {
namespace {

TrainConfig tiny(const std::string& scene = "intersection") {
  TrainConfig c;
  c.scene.scene = scene;
  c.scene.num_agents = 4;
  c.scene = sim::resolve_scene_config(c.scene);
  c.env_steps_per_batch = 60;
  c.hidden = 16;
  c.minibatch = 64;
  c.sgd_epochs = 1;
  return c;
}

std::string temp_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("copo_ckpt_test_" + name)).string();
}

TEST(Checkpoint, RoundTripIsBitExactAndTrainingContinuesIdentically) {
  CopoTrainer a(tiny());
  a.train_iteration();
  a.train_iteration();
  const std::string path = temp_path("roundtrip");
  write_checkpoint_file(path, a.checkpoint());
  CopoTrainer b(tiny());
  b.restore(read_checkpoint_file(path));
  EXPECT_EQ(b.checkpoint().SerializeAsString(), a.checkpoint().SerializeAsString());
  EXPECT_EQ(b.iteration(), 2);
  EXPECT_EQ(b.env_steps(), 120);
  // Both resume the same way: the next iteration starts a new episode with the same seed.
  CopoTrainer c(tiny());
  c.restore(read_checkpoint_file(path));
  b.train_iteration();
  c.train_iteration();
  EXPECT_EQ(b.checkpoint().SerializeAsString(), c.checkpoint().SerializeAsString());
  std::filesystem::remove(path);
}

TEST(Checkpoint, CorruptFilesAreRejectedWithAReason) {
  CopoTrainer a(tiny());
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
  CopoTrainer other(tiny("roundabout"));
  other.train_iteration();
  CopoTrainer t(tiny());
  const std::string before = t.checkpoint().SerializeAsString();
  EXPECT_THROW(t.restore(other.checkpoint()), CheckpointError);
  TrainConfig wide = tiny();
  wide.hidden = 32;
  CopoTrainer w(wide);
  EXPECT_THROW(t.restore(w.checkpoint()), CheckpointError);
  EXPECT_EQ(t.checkpoint().SerializeAsString(), before);
}

TEST(Checkpoint, WriteIsAtomic) {
  CopoTrainer a(tiny());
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

}  // namespace
}  // namespace copo::learner
