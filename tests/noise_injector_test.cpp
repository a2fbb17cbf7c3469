#include "blocks/noise_injector.h"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <stdexcept>
#include <vector>

#include "blocks/constant_source.h"
#include "blocks/framework/block.h"
#include "blocks/framework/context.h"
#include "blocks/framework/diagram.h"
#include "blocks/framework/diagram_builder.h"
#include "tests/error_message_assertions.h"

namespace idlearn {
namespace {

constexpr int kSamples = 20000;
constexpr double kDt = 0.001;

/// constant u -> noise injector, evaluated tick by tick in a Context.
class NoiseRig {
 public:
  NoiseRig(const Eigen::VectorXd& u, const NoiseInjector::Params& params) : diagram_(Build(u, params)) {
    context_ = diagram_.CreateContext();
  }
  /// The corrupted signal at `tick` for `seed`.
  Eigen::VectorXd At(std::uint64_t seed, std::int64_t tick) {
    context_->SetRandomSeed(seed);
    context_->SetTick(tick, static_cast<double>(tick) * kDt);
    diagram_.EvaluateOutputs(*context_);
    return context_->output(output_);
  }
  /// kSamples x size: the corrupted signal over ticks 0 .. kSamples-1.
  Eigen::MatrixXd Sequence(std::uint64_t seed, int samples = kSamples) {
    Eigen::MatrixXd rows(samples, u_size_);
    for (int k = 0; k < samples; ++k) rows.row(k) = At(seed, k).transpose();
    return rows;
  }

 private:
  Diagram Build(const Eigen::VectorXd& u, const NoiseInjector::Params& params) {
    DiagramBuilder builder;
    auto& source = builder.Add<ConstantSource>("source", u);
    auto& noise = builder.Add<NoiseInjector>("noise", params);
    builder.Connect(source.output("value"), noise.input("signal"));
    output_ = noise.output("corrupted");
    u_size_ = static_cast<int>(u.size());
    return builder.Build();
  }
  OutputPort output_;
  int u_size_ = 0;
  Diagram diagram_;
  std::unique_ptr<Context> context_;
};

double Mean(const Eigen::VectorXd& x) { return x.mean(); }
double Std(const Eigen::VectorXd& x) {
  return std::sqrt((x.array() - x.mean()).square().sum() / static_cast<double>(x.size() - 1));
}
double Correlation(const Eigen::VectorXd& x, const Eigen::VectorXd& y) {
  const Eigen::ArrayXd a = x.array() - x.mean(), b = y.array() - y.mean();
  return (a * b).sum() / std::sqrt(a.square().sum() * b.square().sum());
}

/// Checks zero mean, standard deviation `sigma` and Gaussian shape within 4 standard errors.
void ExpectGaussian(const Eigen::VectorXd& noise, double sigma, const char* what) {
  const double n = static_cast<double>(noise.size());
  EXPECT_LT(std::abs(Mean(noise)), 4.0 * sigma / std::sqrt(n)) << what;
  EXPECT_LT(std::abs(Std(noise) - sigma), 4.0 * sigma / std::sqrt(2.0 * n)) << what;
  // Fraction within one sigma: 0.6827 for a Gaussian (binomial standard error).
  const double inside = (noise.array().abs() < sigma).cast<double>().mean();
  EXPECT_NEAR(inside, 0.682689, 4.0 * std::sqrt(0.682689 * 0.317311 / n)) << what;
}

TEST(NoiseInjectorTest, AbsoluteNoiseHasZeroMeanAndTheRequestedStd) {
  const Eigen::Vector3d u(1.0, -2.0, 0.0);
  const Eigen::Vector3d sigma(0.1, 2.0, 1e-4);
  NoiseInjector::Params params{Eigen::Vector3d::Zero(), sigma, Eigen::Vector3d::Zero()};
  NoiseRig rig(u, params);
  const Eigen::MatrixXd y = rig.Sequence(42);
  Eigen::MatrixXd noise = y.rowwise() - u.transpose();
  for (int i = 0; i < 3; ++i) ExpectGaussian(noise.col(i), sigma[i], "component");
  // Components and consecutive ticks uncorrelated.
  const double bound = 4.0 / std::sqrt(static_cast<double>(kSamples));
  EXPECT_LT(std::abs(Correlation(noise.col(0), noise.col(1))), bound);
  EXPECT_LT(std::abs(Correlation(noise.col(0), noise.col(2))), bound);
  EXPECT_LT(std::abs(Correlation(noise.col(1), noise.col(2))), bound);
  for (int i = 0; i < 3; ++i) {
    EXPECT_LT(std::abs(Correlation(noise.col(i).head(kSamples - 1), noise.col(i).tail(kSamples - 1))), bound);
  }
}

TEST(NoiseInjectorTest, GaussianNoiseHelperIsUnbiasedWithEqualStd) {
  const NoiseInjector::Params params = NoiseInjector::GaussianNoise(2, 0.5);
  EXPECT_EQ(params.bias, Eigen::Vector2d::Zero());
  EXPECT_EQ(params.std, Eigen::Vector2d::Constant(0.5));
  EXPECT_EQ(params.relative_std, Eigen::Vector2d::Zero());
  NoiseRig rig(Eigen::Vector2d(3.0, 4.0), params);
  const Eigen::MatrixXd y = rig.Sequence(5);
  ExpectGaussian(y.col(0).array() - 3.0, 0.5, "joint 0");
  ExpectGaussian(y.col(1).array() - 4.0, 0.5, "joint 1");
}

TEST(NoiseInjectorTest, SameSeedSameSequenceOtherSeedOtherSequence) {
  NoiseRig rig(Eigen::Vector2d(1.0, 2.0), NoiseInjector::GaussianNoise(2, 0.3));
  const Eigen::MatrixXd first = rig.Sequence(7, 1000);
  NoiseRig other_rig(Eigen::Vector2d(1.0, 2.0), NoiseInjector::GaussianNoise(2, 0.3));  // another Context
  const Eigen::MatrixXd again = other_rig.Sequence(7, 1000);
  EXPECT_TRUE((first.array() == again.array()).all());
  const Eigen::MatrixXd different = rig.Sequence(8, 1000);
  EXPECT_EQ((first.array() == different.array()).count(), 0);
  // Different seeds give independent streams.
  EXPECT_LT(std::abs(Correlation(first.col(0), different.col(0))), 4.0 / std::sqrt(1000.0));
}

TEST(NoiseInjectorTest, EvaluatingATickAgainGivesTheSameValues) {
  NoiseRig rig(Eigen::Vector2d(1.0, 2.0), NoiseInjector::GaussianNoise(2, 0.3));
  const Eigen::VectorXd at_100 = rig.At(3, 100);
  const Eigen::VectorXd at_100_again = rig.At(3, 100);
  const Eigen::VectorXd at_5 = rig.At(3, 5);
  const Eigen::VectorXd at_100_later = rig.At(3, 100);
  EXPECT_EQ(at_100, at_100_again);
  EXPECT_EQ(at_100, at_100_later);
  EXPECT_NE(at_100, at_5);
}

TEST(NoiseInjectorTest, BiasShiftsTheMeanAndRelativeStdScalesWithTheSignal) {
  const Eigen::Vector4d u(2.0, -3.0, 0.0, -0.5);
  NoiseInjector::Params params{Eigen::Vector4d(0.5, -0.2, 1.0, 0.0), Eigen::Vector4d(0.0, 0.0, 0.0, 0.3),
                               Eigen::Vector4d(0.1, 0.1, 0.1, 0.4)};
  NoiseRig rig(u, params);
  const Eigen::MatrixXd y = rig.Sequence(11);
  // Relative noise only: std = relative_std * |u|, mean = u + bias.
  ExpectGaussian(y.col(0).array() - (2.0 + 0.5), 0.1 * 2.0, "relative, u = 2");
  ExpectGaussian(y.col(1).array() - (-3.0 - 0.2), 0.1 * 3.0, "relative, u = -3");
  // u = 0: no relative noise at all, only the bias.
  EXPECT_TRUE((y.col(2).array() == 1.0).all());
  // Both terms: one Gaussian of std a + b |u| = 0.3 + 0.4 * 0.5 (the KUKA study's acceleration noise).
  ExpectGaussian(y.col(3).array() + 0.5, 0.3 + 0.4 * 0.5, "absolute + relative");
}

TEST(NoiseInjectorTest, ZeroStdPassesTheSignalThroughExactly) {
  const Eigen::Vector2d u(0.123456789, -9.87654321);
  NoiseRig rig(u, NoiseInjector::GaussianNoise(2, 0.0));
  for (int k = 0; k < 10; ++k) EXPECT_EQ(rig.At(1, k), Eigen::VectorXd(u));
}

TEST(NoiseInjectorTest, RejectsInvalidParameters) {
  EXPECT_THROW(NoiseInjector(NoiseInjector::GaussianNoise(2, -1.0)), std::invalid_argument);
  EXPECT_THROW(NoiseInjector(NoiseInjector::GaussianNoise(2, std::nan(""))), std::invalid_argument);
  EXPECT_THROW(NoiseInjector(NoiseInjector::GaussianNoise(2, std::numeric_limits<double>::infinity())),
               std::invalid_argument);
  NoiseInjector::Params relative = NoiseInjector::GaussianNoise(2, 0.1);
  relative.relative_std[1] = -0.1;
  EXPECT_THROW(NoiseInjector{relative}, std::invalid_argument);
  NoiseInjector::Params bias = NoiseInjector::GaussianNoise(2, 0.1);
  bias.bias[0] = std::nan("");
  EXPECT_THROW(NoiseInjector{bias}, std::invalid_argument);
  NoiseInjector::Params sizes = NoiseInjector::GaussianNoise(2, 0.1);
  sizes.bias = Eigen::Vector3d::Zero();
  EXPECT_THROW(NoiseInjector{sizes}, std::invalid_argument);
  EXPECT_THROW(NoiseInjector(NoiseInjector::GaussianNoise(0, 0.1)), std::invalid_argument);
  EXPECT_NO_THROW(NoiseInjector injector(NoiseInjector::GaussianNoise(3, 0.1)));
  NoiseInjector::Params negative = NoiseInjector::GaussianNoise(3, 0.1);
  negative.std[2] = -0.5;
  EXPECT_THROWS_MESSAGE(NoiseInjector rejected(negative), std::invalid_argument, "component 2");
}

}  // namespace
}  // namespace idlearn
