// cosim fit's Levenberg–Marquardt and statistics on problems with known answers.
#include "cosim/fit_solver.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace cosim {
namespace {

using Eigen::VectorXd;

/// y = a·exp(−b·t) sampled at t = 0, 0.1, ..., plus seeded noise.
struct Decay {
  std::vector<double> t, y;
  explicit Decay(double a, double b, double noise, unsigned seed = 7) {
    std::mt19937 rng(seed);
    std::normal_distribution<double> n(0.0, noise);
    for (int i = 0; i < 50; ++i) {
      t.push_back(0.1 * i);
      y.push_back(a * std::exp(-b * t.back()) + (noise > 0 ? n(rng) : 0.0));
    }
  }
  ResidualBatch residuals() const {
    return [this](const std::vector<VectorXd>& points) {
      std::vector<std::optional<VectorXd>> out;
      for (const VectorXd& x : points) {
        if (x[1] < 0.0) {  // a value the model refuses
          out.emplace_back();
          continue;
        }
        VectorXd r(static_cast<Eigen::Index>(t.size()));
        for (std::size_t i = 0; i < t.size(); ++i)
          r[static_cast<Eigen::Index>(i)] = x[0] * std::exp(-x[1] * t[i]) - y[i];
        out.emplace_back(r);
      }
      return out;
    };
  }
};

TEST(StudentT, QuantilesMatchTheTables) {
  EXPECT_NEAR(student_t_quantile(0.975, 1), 12.7062, 1e-4);
  EXPECT_NEAR(student_t_quantile(0.975, 10), 2.2281, 1e-4);
  EXPECT_NEAR(student_t_quantile(0.975, 30), 2.0423, 1e-4);
  EXPECT_NEAR(student_t_quantile(0.975, 100000), 1.95997, 1e-4);
  EXPECT_NEAR(student_t_quantile(0.5, 5), 0.0, 1e-12);
  EXPECT_NEAR(student_t_quantile(0.025, 10), -2.2281, 1e-4);
}

TEST(LevenbergMarquardt, FindsTheExactParametersOfNoiselessData) {
  const Decay data(2.0, 1.5, 0.0);
  const LmResult r =
      levenberg_marquardt(data.residuals(), Eigen::Vector2d(1.0, 0.5), {FitBounds{}, FitBounds{}});
  EXPECT_TRUE(r.converged) << r.stop_reason;
  EXPECT_NEAR(r.x[0], 2.0, 1e-7);
  EXPECT_NEAR(r.x[1], 1.5, 1e-7);
  EXPECT_LT(r.cost, 1e-14);
  EXPECT_EQ(r.dof, 48);
}

TEST(LevenbergMarquardt, IntervalsFromTheCovarianceCoverTheTruth) {
  const Decay data(2.0, 1.5, 0.02);
  const LmResult r =
      levenberg_marquardt(data.residuals(), Eigen::Vector2d(1.0, 0.5), {FitBounds{}, FitBounds{}});
  ASSERT_TRUE(r.converged) << r.stop_reason;
  ASSERT_TRUE(r.identifiable);
  // σ² estimates the noise's variance.
  EXPECT_NEAR(std::sqrt(r.sigma2), 0.02, 0.006);
  for (int i = 0; i < 2; ++i) {
    EXPECT_GT(r.standard_errors[i], 0.0);
    EXPECT_LT(r.standard_errors[i], 0.1);
  }
  EXPECT_LE(std::abs(r.x[0] - 2.0), r.t975 * r.standard_errors[0]);
  EXPECT_LE(std::abs(r.x[1] - 1.5), r.t975 * r.standard_errors[1]);
  EXPECT_NEAR(r.correlation(0, 0), 1.0, 1e-12);
  EXPECT_NEAR(r.correlation(0, 1), r.correlation(1, 0), 1e-12);
  EXPECT_GT(r.correlation(0, 1), 0.0);  // a larger amplitude needs a faster decay
}

TEST(LevenbergMarquardt, StaysWithinItsBounds) {
  const Decay data(2.0, 1.5, 0.0);
  const LmResult r = levenberg_marquardt(data.residuals(), Eigen::Vector2d(1.0, 0.5),
                                         {FitBounds{0.0, 1.8}, FitBounds{0.0, 10.0}});
  EXPECT_LE(r.x[0], 1.8);
  EXPECT_NEAR(r.x[0], 1.8, 1e-9);  // the best amplitude lies beyond the bound
}

TEST(LevenbergMarquardt, PointsTheModelRefusesAreStepsNotTaken) {
  // From b = 0.05 a full step would go below 0, which the model refuses.
  const Decay data(1.0, 0.01, 0.0);
  const LmResult r =
      levenberg_marquardt(data.residuals(), Eigen::Vector2d(3.0, 0.05), {FitBounds{}, FitBounds{}});
  EXPECT_TRUE(r.converged) << r.stop_reason;
  EXPECT_NEAR(r.x[1], 0.01, 1e-6);
}

TEST(LevenbergMarquardt, NamesParametersTheDataCannotTellApart) {
  // y = (a + c)·t: only the sum is determined.
  std::vector<double> t{0, 1, 2, 3, 4, 5};
  const ResidualBatch f = [&t](const std::vector<VectorXd>& points) {
    std::vector<std::optional<VectorXd>> out;
    for (const VectorXd& x : points) {
      VectorXd r(6);
      for (int i = 0; i < 6; ++i)
        r[i] = (x[0] + x[2]) * t[static_cast<std::size_t>(i)] + x[1] -
               2.0 * t[static_cast<std::size_t>(i)] - 1.0;
      out.emplace_back(r);
    }
    return out;
  };
  const LmResult r = levenberg_marquardt(f, VectorXd::Constant(3, 0.5), std::vector<FitBounds>(3));
  EXPECT_FALSE(r.identifiable);
  EXPECT_EQ(r.unidentifiable, (std::vector<int>{0, 2}));
  EXPECT_TRUE(std::isnan(r.standard_errors[0]));
  EXPECT_NEAR(r.x[0] + r.x[2], 2.0, 1e-6);
  EXPECT_NEAR(r.x[1], 1.0, 1e-6);
}

TEST(LevenbergMarquardt, RefusesAStartItCannotEvaluateAndTooFewResiduals) {
  const Decay data(1.0, 1.0, 0.0);
  EXPECT_THROW(
      levenberg_marquardt(data.residuals(), Eigen::Vector2d(1.0, -1.0), {FitBounds{}, FitBounds{}}),
      std::runtime_error);
  const ResidualBatch two = [](const std::vector<VectorXd>& points) {
    return std::vector<std::optional<VectorXd>>(points.size(), VectorXd::Zero(2));
  };
  EXPECT_THROW(levenberg_marquardt(two, VectorXd::Zero(2), std::vector<FitBounds>(2)),
               std::invalid_argument);
}

}  // namespace
}  // namespace cosim
