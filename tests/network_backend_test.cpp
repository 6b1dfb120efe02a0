// The update on oneDNN against the Eigen reference, the bf16 ratio at the start of an update,
// and the precision / matmul settings.
#include "learner/network_backend.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "actor/experiment_config.h"
#include "common/config/config_error.h"
#include "common/nn/vector_kernels.h"
#include "learner/local_trainer.h"
#include "train_test_config.h"

namespace copo::learner {
namespace {

TrainConfig small_config(const std::string& matmul, const std::string& precision) {
  TrainConfig c = test::small_train_config("intersection", 8, 200, 64);
  c.algorithm = Algorithm::kCopo;
  c.minibatch = 256;
  c.sgd_epochs = 2;
  c.matmul = matmul;
  c.precision = precision;
  return c;
}

std::vector<float> params_of(LocalTrainer& t) {
  std::vector<float> p(t.policy().params().begin(), t.policy().params().end());
  for (int s = 0; s < 3; ++s)
    p.insert(p.end(), t.value(s).params().begin(), t.value(s).params().end());
  return p;
}

// sum |dA - dB| / sum |dA| for the parameter changes dA, dB of two updates from the same start.
double relative_change_difference(const std::vector<float>& start, const std::vector<float>& a,
                                  const std::vector<float>& b) {
  double diff = 0, norm = 0;
  for (size_t i = 0; i < start.size(); ++i) {
    diff += std::abs(double(a[i]) - b[i]);
    norm += std::abs(double(a[i]) - start[i]);
  }
  return diff / norm;
}

bool avx512() { return nn::cpu_matmul_support().isa.rfind("avx512", 0) == 0; }

TEST(NetworkBackend, OneDnnUpdatesFollowTheEigenReference) {
  LocalTrainer reference(small_config("eigen", "fp32"));
  const std::vector<float> start = params_of(reference);
  Batch batch;
  reference.collector().collect(reference.policy(), reference.lcf(), batch);
  ASSERT_GT(batch.size(), 256);
  const IterationStats r = reference.update(batch);
  const std::vector<float> after_ref = params_of(reference);
  EXPECT_EQ(reference.backend_description(), "eigen fp32");

  LocalTrainer fp32(small_config("onednn", "fp32"));
  EXPECT_EQ(params_of(fp32), start);  // the same initialisation
  const IterationStats f = fp32.update(batch);
  // Float summation order only: the updates agree to a small fraction of their size (Adam turns
  // rounding noise in near-zero gradients into full-size steps, hence not to float precision).
  EXPECT_LT(relative_change_difference(start, after_ref, params_of(fp32)), 0.02);
  EXPECT_NEAR(f.policy_loss, r.policy_loss, 1e-3 * std::abs(r.policy_loss) + 1e-5);
  for (int s = 0; s < 3; ++s) EXPECT_NEAR(f.value_loss[s], r.value_loss[s], 1e-3 * r.value_loss[s]);
  EXPECT_NEAR(f.lcf_s, r.lcf_s, 1e-2 * std::abs(r.lcf_s) + 1e-6);
  EXPECT_NEAR(fp32.lcf().p, reference.lcf().p, 1e-4);

  if (!avx512()) GTEST_SKIP() << "bf16 matmuls need AVX-512 here";
  LocalTrainer bf16(small_config("onednn", "bf16"));
  const IterationStats b = bf16.update(batch);
  EXPECT_TRUE(bf16.bf16());
  // bf16 rounds inputs and weights to 8 bits: the same direction, not the same digits.
  EXPECT_LT(relative_change_difference(start, after_ref, params_of(bf16)), 0.5);
  EXPECT_NEAR(b.value_loss[0], r.value_loss[0], 0.05 * r.value_loss[0]);
}

// The ratio of the first minibatch: 1 in fp32 (the actors' fp32 forward equals the learner's to
// float rounding), and 1 in bf16 too, where the loss takes the learner's own log-probabilities
// as the base (against the actors' the bf16 forward would be off by its rounding).
TEST(NetworkBackend, RatioStartsAtOne) {
  for (const std::string precision : {"fp32", "bf16"}) {
    if (precision == "bf16" && !avx512()) continue;
    LocalTrainer t(small_config("onednn", precision));
    // A fresh policy's outputs hardly depend on its inputs (output weights of norm 0.01); give
    // them a trained policy's spread, where bf16 rounding shows (measured in a 200 k run: the
    // behaviour ratio's p99 grew from 1e-4 to 3e-2 over the first 70 k env steps).
    t.policy().weight(2) *= 100.0f;
    const IterationStats s = t.train_iteration();
    EXPECT_LT(s.ratio_dev_p99, 1e-3) << precision;
    EXPECT_LE(s.ratio_dev_p50, s.ratio_dev_p99) << precision;
    if (precision == "fp32") {
      EXPECT_LT(s.behaviour_ratio_dev_p99, 1e-3);
    } else {
      // What the proximal base removes: the bf16 forward against the actors' fp32 one.
      EXPECT_GT(s.behaviour_ratio_dev_p99, 1e-3);
      EXPECT_LT(s.behaviour_ratio_dev_p99, 0.2);
    }
  }
}

// Stale or hostile behaviour log-probabilities (an actor far behind the learner) must not blow
// up the update: bf16's proximal weight is truncated, and a non-finite gradient skips its step.
TEST(NetworkBackend, FarOffBehaviourLogProbabilitiesKeepTheNetworksFinite) {
  for (const std::string precision : {"fp32", "bf16"}) {
    if (precision == "bf16" && !avx512()) continue;
    LocalTrainer t(small_config("onednn", precision));
    Batch batch;
    t.collector().collect(t.policy(), t.lcf(), batch);
    for (int j = 0; j < batch.size(); j += 3) batch.logp(j) = -1e30f;  // pi_behaviour ~ 0
    t.update(batch);
    EXPECT_TRUE(nn::all_finite(t.policy().params().data(), t.policy().params().size()))
        << precision;
    for (int s = 0; s < 3; ++s)
      EXPECT_TRUE(nn::all_finite(t.value(s).params().data(), t.value(s).params().size()));
    EXPECT_TRUE(std::isfinite(t.lcf().p) && std::isfinite(t.lcf().q)) << precision;
  }
  const float ok[3] = {1.0f, -2.0f, 0.0f}, bad[3] = {1.0f, std::nanf(""), 0.0f};
  const float inf[2] = {0.0f, -std::numeric_limits<float>::infinity()};
  EXPECT_TRUE(nn::all_finite(ok, 3));
  EXPECT_FALSE(nn::all_finite(bad, 3));
  EXPECT_FALSE(nn::all_finite(inf, 2));
}

// The LCF step's gradients over minibatches of a retained batch are the gradients over those
// columns, on every backend and precision: oneDNN's kept activations are those of a forward over
// the same samples (its products do not depend on which pass computes a sample).
TEST(NetworkBackend, RetainedGradientsAreTheGradientsOverTheColumns) {
  for (const auto& [matmul, precision] : std::vector<std::pair<std::string, std::string>>{
           {"eigen", "fp32"}, {"onednn", "fp32"}, {"onednn", "bf16"}}) {
    if (precision == "bf16" && !avx512()) continue;
    SCOPED_TRACE(matmul + " " + precision);
    TrainConfig c = small_config(matmul, precision);
    c.minibatch = 64;
    Rng init(3);
    nn::Mlp<float> policy({12, 32, 32, 4}), old({12, 32, 32, 4});
    policy.init_normc(init, 1.0, 0.5);
    old.init_normc(init, 1.0, 0.5);
    std::vector<nn::Mlp<float>> values;
    values.emplace_back(std::vector<int>{12, 32, 32, 1});
    values.back().init_normc(init, 1.0, 0.01);
    const auto backend = make_network_backend(c, &policy, &old, &values);
    Mat<float> x(12, 200);
    for (int j = 0; j < x.size(); ++j) x.data()[j] = static_cast<float>(init.normal());
    std::vector<int> cols(100);
    for (int j = 0; j < 100; ++j) cols[j] = (j * 37 + 11) % 200;  // a shuffled subset
    Mat<float> sub(12, 100);
    for (int j = 0; j < 100; ++j) sub.col(j) = x.col(cols[j]);
    // A loss whose gradient depends on the outputs and on the sample's position in the subset.
    const OutputGradient loss = [](const Mat<float>& out, int begin, Mat<float>& d) {
      d = out;
      for (int j = 0; j < d.cols(); ++j) d.col(j) *= 0.01f * float(begin + j + 1);
    };
    for (PolicyNet net : {PolicyNet::kCurrent, PolicyNet::kOld}) {
      nn::Mlp<float>& m = net == PolicyNet::kOld ? old : policy;
      backend->gradient(net, sub, loss);
      const std::vector<float> direct(m.grads().begin(), m.grads().end());
      backend->retain(net, x);
      backend->retained_gradient(net, cols.data(), 100, loss);
      const std::vector<float> kept(m.grads().begin(), m.grads().end());
      double diff = 0, norm = 0;
      for (size_t i = 0; i < direct.size(); ++i) {
        diff = std::max(diff, std::abs(double(direct[i]) - kept[i]));
        norm = std::max(norm, std::abs(double(direct[i])));
      }
      EXPECT_GT(norm, 0.0);
      EXPECT_LE(diff, 1e-6 * norm);
    }
  }
}

TEST(NetworkBackend, SettingsAreCheckedByName) {
  const std::string base = "scene { name: \"roundabout\" }\nalgorithm: \"copo\"\n";
  EXPECT_EQ(parse_experiment_text(base, "x").precision, "auto");
  EXPECT_EQ(parse_experiment_text(base, "x").matmul, "onednn");
  EXPECT_EQ(parse_experiment_text(base + "precision: \"bf16\"\n", "x").precision, "bf16");
  try {
    parse_experiment_text(base + "precision: \"fp16\"\n", "cfg.pbtxt");
    FAIL() << "fp16 accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("precision"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("fp16"), std::string::npos) << e.what();
  }
  EXPECT_THROW(parse_experiment_text(base + "matmul: \"blas\"\n", "x"), ConfigError);
  EXPECT_THROW(parse_experiment_text(base + "matmul: \"eigen\"\nprecision: \"bf16\"\n", "x"),
               ConfigError);
  // The settings travel with the config: a checkpoint's config keeps them.
  TrainConfig c = parse_experiment_text(base + "precision: \"fp32\"\n", "x");
  EXPECT_EQ(from_proto(to_proto(c)).precision, "fp32");
}

}  // namespace
}  // namespace copo::learner
