// Policy exports: an export evaluates exactly as its checkpoint does, is a small fraction of its
// size, and a corrupt or mismatched file is refused with a reason.
#include "learner/policy_export.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "actor/evaluation.h"
#include "actor/experiment_config.h"
#include "common/config/config_error.h"
#include "learner/checkpoint.h"
#include "learner/local_trainer.h"
#include "learner/weights_import.h"
#include "train_test_config.h"

namespace copo::learner {
namespace {

TrainConfig tiny() {
  TrainConfig c = test::small_train_config("intersection", 4, 60);
  c.minibatch = 64;
  c.sgd_epochs = 1;
  return c;
}

std::string temp_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("copo_export_test_" + name)).string();
}

std::string bytes_of(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

EpisodeOutcome one_episode(const TrainedPolicy& p) {
  sim::Scene scene(p.config.scene);
  Rng rng(5);
  return run_episode(scene, p.config, p.policy, p.lcf, 77, rng);
}

TEST(PolicyExport, EvaluatesExactlyAsItsCheckpoint) {
  LocalTrainer t(tiny());
  t.train_iteration();
  t.lcf().p = 0.3;  // a non-default LCF must travel too
  const std::string ckpt_path = temp_path("ckpt.bin"), export_path = temp_path("policy.bin");
  write_checkpoint_file(ckpt_path, t.checkpoint());
  const std::string ckpt_bytes = bytes_of(ckpt_path);
  write_policy_export(export_path,
                      export_policy(read_checkpoint_file(ckpt_path), "ckpt.bin", ckpt_bytes));
  const TrainedPolicy a = load_trained_policy(ckpt_path), b = load_trained_policy(export_path);
  auto params = [](const nn::Mlp<float>& n) {
    return std::vector<float>(n.params().begin(), n.params().end());
  };
  EXPECT_EQ(params(a.policy), params(b.policy));
  EXPECT_EQ(params(b.policy), params(t.policy()));
  EXPECT_EQ(b.lcf.p, 0.3);
  EXPECT_EQ(b.env_steps, t.env_steps());
  EXPECT_EQ(to_proto(a.config).SerializeAsString(), to_proto(b.config).SerializeAsString());
  const EpisodeOutcome x = one_episode(a), y = one_episode(b);
  EXPECT_EQ(x.ended, y.ended);
  EXPECT_EQ(x.reward_sum, y.reward_sum);
  // The policy and LCF only: a checkpoint carries three value networks and Adam's moments.
  EXPECT_LT(std::filesystem::file_size(export_path) * 10, std::filesystem::file_size(ckpt_path));
  const proto::PolicyExport e = read_policy_export(export_path);
  EXPECT_EQ(e.source(), "ckpt.bin");
  EXPECT_EQ(e.source_checksum(), fnv1a64(ckpt_bytes));
  // Settings apply to the saved config (e.g. evaluation with another agent count).
  EXPECT_EQ(load_trained_policy(export_path, {"num_agents=3"}).config.scene.num_agents, 3);
  EXPECT_THROW(load_trained_policy(export_path, {"num_agent=3"}), ConfigError);
  std::filesystem::remove(ckpt_path);
  std::filesystem::remove(export_path);
}

void expect_refused(const std::string& bytes, const std::string& words) {
  const std::string path = temp_path("bad.bin");
  {
    std::ofstream out(path, std::ios::binary);
    out << bytes;
  }
  try {
    load_trained_policy(path);
    ADD_FAILURE() << "accepted; expected '" << words << "'";
  } catch (const CheckpointError& e) {
    EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
  std::filesystem::remove(path);
}

TEST(PolicyExport, CorruptOrMismatchedFilesAreRefusedWithAReason) {
  LocalTrainer t(tiny());
  const std::string path = temp_path("good.bin");
  write_policy_export(path, export_policy(t.checkpoint(), "x", ""));
  const std::string good = bytes_of(path);
  std::string flipped = good;
  flipped[good.size() / 2] ^= 0x10;
  expect_refused(flipped, "checksum mismatch");
  expect_refused(good.substr(0, good.size() - 9), "truncated");
  expect_refused("XXXXXXXX" + good.substr(8), "neither a checkpoint nor a policy export");
  expect_refused("", "neither a checkpoint nor a policy export");
  // A well-framed export whose policy does not fit its own config.
  proto::PolicyExport e = export_policy(t.checkpoint(), "x", "");
  e.mutable_policy()->mutable_params()->RemoveLast();
  write_policy_export(path, e);
  expect_refused(bytes_of(path), "parameters, its layer sizes need");
  e = export_policy(t.checkpoint(), "x", "");
  e.set_lcf_q(std::numeric_limits<double>::quiet_NaN());
  write_policy_export(path, e);
  expect_refused(bytes_of(path), "LCF parameters are not finite");
  e = export_policy(t.checkpoint(), "x", "");
  e.mutable_config()->set_hidden(32);
  write_policy_export(path, e);
  expect_refused(bytes_of(path), "hidden layers");
  EXPECT_THROW(load_trained_policy(temp_path("missing.bin")), CheckpointError);
}

}  // namespace
}  // namespace copo::learner

namespace copo::learner {
namespace {

void write_text(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

// A policy trained elsewhere, as a weights file: its export evaluates exactly as the same
// network built here (the layout is ours), and carries the LCF it was given.
TEST(WeightsImport, ExportOfAWeightsFileIsThatNetwork) {
  const TrainConfig c = tiny();
  LocalTrainer t(c);  // a network of the right shape with non-trivial weights
  const nn::Mlp<float>& net = t.policy();
  std::string text = "copo-weights 1\n";
  for (int s : net.sizes()) text += std::to_string(s) + " ";
  text += "\n";
  char buf[32];
  for (float p : net.params()) {
    std::snprintf(buf, sizeof buf, "%.9g\n", p);
    text += buf;
  }
  const std::string w = temp_path("weights.txt"), out = temp_path("imported.bin");
  write_text(w, text);
  write_policy_export(out, import_policy(to_proto(c), read_weights_text(w), 0.4, 0.05, w));
  const TrainedPolicy p = load_trained_policy(out);
  ASSERT_EQ(p.policy.sizes(), net.sizes());
  for (size_t k = 0; k < net.num_params(); ++k) ASSERT_EQ(p.policy.params()[k], net.params()[k]);
  EXPECT_NEAR(p.lcf.mean(), 0.4, 1e-12);
  EXPECT_NEAR(p.lcf.stddev(), 0.05, 1e-12);
  TrainedPolicy same = p;
  same.policy = net;
  const EpisodeOutcome a = one_episode(p), b = one_episode(same);
  EXPECT_EQ(a.ended, b.ended);
  EXPECT_EQ(a.reward_sum, b.reward_sum);
  EXPECT_THROW(import_policy(to_proto(c), read_weights_text(w), 1.0, 0.05, w), std::runtime_error);
  EXPECT_THROW(import_policy(to_proto(c), read_weights_text(w), 0.0, 0.0, w), std::runtime_error);
  std::filesystem::remove(w);
  std::filesystem::remove(out);
}

TEST(WeightsImport, MalformedWeightsFilesAreRefusedWithAReason) {
  const std::string w = temp_path("bad_weights.txt");
  auto refused = [&](const std::string& text, const std::string& reason) {
    write_text(w, text);
    try {
      read_weights_text(w);
      ADD_FAILURE() << "accepted: " << text;
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(reason), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(w), std::string::npos) << e.what();
    }
  };
  refused("npz 1\n2 1\n1 2 3\n", "not a weights file");
  refused("copo-weights 1\n2 x\n1 2 3\n", "line 2");
  refused("copo-weights 1\n2 1\n1 2\n", "2 parameters, the sizes need 3");
  refused("copo-weights 1\n2 1\n1 2 3 4\n", "4 parameters, the sizes need 3");
  refused("copo-weights 1\n2 1\n1 two 3\n", "parameter 1 is not a number");
  refused("copo-weights 1\n2 0\n1\n", "out of range");
  write_text(w, "copo-weights 1\n2 1\n1 2 3\n");
  EXPECT_EQ(read_weights_text(w).params, (std::vector<float>{1, 2, 3}));
  std::filesystem::remove(w);
}

}  // namespace
}  // namespace copo::learner
