#include <gtest/gtest.h>

#include "common/nn/adam.h"
#include "common/nn/mlp.h"

namespace copo::nn {
namespace {

using MlpD = Mlp<double>;

// L = sum(C .* f(X)) for a fixed random C: dL/dY = C.
double probe_loss(const MlpD& net, const MlpD::Matrix& x, const MlpD::Matrix& c) {
  MlpD::Workspace ws;
  return (net.forward(x, ws).array() * c.array()).sum();
}

TEST(Mlp, LayoutAndNamedViews) {
  MlpD net({5, 7, 3});
  EXPECT_EQ(net.num_params(), 5u * 7 + 7 + 7 * 3 + 3);
  EXPECT_EQ(net.param_names(), (std::vector<std::string>{"layer0.weight", "layer0.bias",
                                                         "layer1.weight", "layer1.bias"}));
  net.weight(1)(2, 4) = 1.5;
  net.bias(0)(6) = -2.0;
  // Weights then bias, layer by layer, column-major weights.
  EXPECT_EQ(net.params()[5 * 7 + 7 + 4 * 3 + 2], 1.5);
  EXPECT_EQ(net.params()[5 * 7 + 6], -2.0);
}

TEST(Mlp, NormcInitialisation) {
  MlpD net({20, 64, 64, 4});
  Rng rng(3);
  net.init_normc(rng, 1.0, 0.01);
  for (int k = 0; k < 3; ++k) {
    const double expected = k == 2 ? 0.01 : 1.0;
    for (int i = 0; i < net.weight(k).rows(); ++i)
      EXPECT_NEAR(net.weight(k).row(i).norm(), expected, 1e-12);
    EXPECT_EQ(net.bias(k).norm(), 0.0);
  }
}

// Backprop against central finite differences, for every parameter and every input.
TEST(Mlp, GradientsMatchFiniteDifferences) {
  MlpD net({6, 8, 5, 3});
  Rng rng(7);
  net.init_normc(rng, 1.0, 0.5);
  for (int k = 0; k < net.num_layers(); ++k) net.bias(k).setRandom();
  const MlpD::Matrix x = MlpD::Matrix::Random(6, 4), c = MlpD::Matrix::Random(3, 4);
  MlpD::Workspace ws;
  net.forward(x, ws);
  net.zero_grad();
  MlpD::Matrix dx;
  net.backward(c, ws, &dx);
  const double h = 1e-6;
  for (size_t i = 0; i < net.num_params(); ++i) {
    const double saved = net.params()[i];
    net.params()[i] = saved + h;
    const double up = probe_loss(net, x, c);
    net.params()[i] = saved - h;
    const double down = probe_loss(net, x, c);
    net.params()[i] = saved;
    const double fd = (up - down) / (2 * h);
    EXPECT_NEAR(net.grads()[i], fd, 1e-4 * std::max(1.0, std::abs(fd))) << "param " << i;
  }
  for (int i = 0; i < x.size(); ++i) {
    MlpD::Matrix xp = x, xm = x;
    xp(i) += h;
    xm(i) -= h;
    const double fd = (probe_loss(net, xp, c) - probe_loss(net, xm, c)) / (2 * h);
    EXPECT_NEAR(dx(i), fd, 1e-4 * std::max(1.0, std::abs(fd))) << "input " << i;
  }
}

TEST(Mlp, BackwardAccumulatesUntilZeroed) {
  MlpD net({3, 4, 2});
  Rng rng(1);
  net.init_normc(rng);
  const MlpD::Matrix x = MlpD::Matrix::Random(3, 5), c = MlpD::Matrix::Random(2, 5);
  MlpD::Workspace ws;
  net.forward(x, ws);
  net.zero_grad();
  net.backward(c, ws);
  const std::vector<double> once(net.grads().begin(), net.grads().end());
  net.forward(x, ws);
  net.backward(c, ws);
  for (size_t i = 0; i < once.size(); ++i) EXPECT_NEAR(net.grads()[i], 2 * once[i], 1e-12);
}

TEST(Mlp, RejectsWrongInputSize) {
  MlpD net({3, 2});
  MlpD::Workspace ws;
  EXPECT_THROW(net.forward(MlpD::Matrix::Zero(4, 1), ws), std::invalid_argument);
}

TEST(Adam, FirstStepMovesByLearningRateAndConverges) {
  Adam<double> adam(2, {0.1, 0.9, 0.999, 1e-8});
  std::vector<double> p = {1.0, -2.0}, g = {0.5, -3.0};
  adam.step(p, g);
  // With bias correction the first step is lr * sign(g).
  EXPECT_NEAR(p[0], 0.9, 1e-8);
  EXPECT_NEAR(p[1], -1.9, 1e-8);
  // Minimises a quadratic (x - 3)^2 + (y + 1)^2.
  for (int t = 0; t < 2000; ++t) {
    g = {2 * (p[0] - 3), 2 * (p[1] + 1)};
    adam.step(p, g);
  }
  EXPECT_NEAR(p[0], 3.0, 1e-3);
  EXPECT_NEAR(p[1], -1.0, 1e-3);
  EXPECT_EQ(adam.steps(), 2001);
  EXPECT_THROW(adam.step(p, std::vector<double>{1.0}), std::invalid_argument);
}

}  // namespace
}  // namespace copo::nn
