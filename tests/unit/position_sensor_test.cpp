// Position sensor (the overhead camera): exact sampling, quantisation, seeded Gaussian noise
// that is reproducible bit for bit, and the speed estimate with its optional low-pass.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "position_sensor/position_sensor_model.hpp"

namespace cosim {
namespace {

constexpr double kStepS = 0.1;  // the camera's period
constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

/// The measured positions of `samples` steps of a vehicle at rest at `position_m`.
std::vector<double> measure_at_rest(const PositionSensorConfig& config, std::uint64_t stream,
                                    int samples, double position_m = 2.0) {
  PositionSensorModel sensor(config, stream);
  std::vector<double> measured;
  for (int k = 0; k < samples; ++k) {
    measured.push_back(sensor.step({position_m}, kStepS).measured_position_m);
  }
  return measured;
}

PositionSensorConfig noisy(double noise_std_m, std::uint64_t seed = 1) {
  PositionSensorConfig config;
  config.noise_std_m = noise_std_m;
  config.seed = seed;
  return config;
}

TEST(PositionSensor, WithoutNoiseOrQuantisationGivesTheExactPositionAndDifferenceQuotient) {
  PositionSensorModel sensor(PositionSensorConfig{});
  EXPECT_TRUE(sensor.direct_feedthrough());
  double previous_m = 0.0;
  for (int k = 0; k < 50; ++k) {
    const double t = k * kStepS;
    const double position_m = 0.3 + 0.4 * t + 0.05 * t * t;  // accelerating
    const PositionSensorOutputs out = sensor.step({position_m}, kStepS);
    EXPECT_EQ(out.measured_position_m, position_m);
    // The first sample has nothing to difference: its estimate is initial_speed_mps = 0.
    EXPECT_EQ(out.estimated_speed_mps, k == 0 ? 0.0 : (position_m - previous_m) / kStepS)
        << "step " << k;
    previous_m = position_m;
  }
}

TEST(PositionSensor, FirstEstimateIsTheInitialSpeed) {
  PositionSensorConfig config;
  config.initial_speed_mps = 0.8;
  PositionSensorModel sensor(config);
  EXPECT_EQ(sensor.step({1.0}, kStepS).estimated_speed_mps, 0.8);
  EXPECT_DOUBLE_EQ(sensor.step({1.05}, kStepS).estimated_speed_mps, 0.5);
}

TEST(PositionSensor, QuantisationRoundsToTheResolution) {
  PositionSensorConfig config;
  config.resolution_m = 0.005;  // 5 mm camera pixels on the floor
  PositionSensorModel sensor(config);
  // 24.68, 24.48, -1.48 and 0 resolution steps.
  EXPECT_DOUBLE_EQ(sensor.step({0.1234}, kStepS).measured_position_m, 0.125);
  const PositionSensorOutputs second = sensor.step({0.1224}, kStepS);
  EXPECT_DOUBLE_EQ(second.measured_position_m, 0.120);
  EXPECT_DOUBLE_EQ(second.estimated_speed_mps, (0.120 - 0.125) / kStepS);  // from measurements
  EXPECT_DOUBLE_EQ(sensor.step({-0.0074}, kStepS).measured_position_m, -0.005);
  EXPECT_EQ(sensor.step({0.0}, kStepS).measured_position_m, 0.0);

  // Along a ramp: every measurement is a whole number of steps, within half a step.
  for (int k = 0; k < 1000; ++k) {
    const double position_m = 0.000123 + 0.0007 * k;
    const double measured_m = sensor.step({position_m}, kStepS).measured_position_m;
    const double steps = measured_m / config.resolution_m;
    EXPECT_NEAR(steps, std::round(steps), 1e-9) << position_m;
    EXPECT_LE(std::abs(measured_m - position_m), 0.5 * config.resolution_m + 1e-12) << position_m;
  }
}

TEST(PositionSensor, NoisyMeasurementsAreQuantisedToo) {
  PositionSensorConfig config = noisy(0.01);
  config.resolution_m = 0.004;
  for (double measured_m : measure_at_rest(config, 0, 200)) {
    const double steps = measured_m / config.resolution_m;
    EXPECT_NEAR(steps, std::round(steps), 1e-9) << measured_m;
  }
}

TEST(PositionSensor, SameSeedAndStreamGiveTheIdenticalSequence) {
  const PositionSensorConfig config = noisy(0.01, 42);
  const std::vector<double> first = measure_at_rest(config, 3, 1000);
  const std::vector<double> second = measure_at_rest(config, 3, 1000);
  ASSERT_EQ(first.size(), second.size());
  for (std::size_t k = 0; k < first.size(); ++k) {
    EXPECT_EQ(first[k], second[k]) << "sample " << k;  // bit for bit
  }
}

TEST(PositionSensor, AnotherSeedOrStreamGivesAnotherSequence) {
  const std::vector<double> reference = measure_at_rest(noisy(0.01, 1), 0, 100);
  const std::vector<std::vector<double>> others = {
      measure_at_rest(noisy(0.01, 2), 0, 100),  // another seed
      measure_at_rest(noisy(0.01, 1), 1, 100),  // another stream (the next vehicle)
      measure_at_rest(noisy(0.01, 2), 1, 100),
  };
  for (const std::vector<double>& other : others) {
    int equal = 0;
    for (std::size_t k = 0; k < reference.size(); ++k) equal += reference[k] == other[k];
    EXPECT_EQ(equal, 0);
  }
  // The default stream is stream 0.
  PositionSensorModel default_stream(noisy(0.01, 1));
  EXPECT_EQ(default_stream.step({2.0}, kStepS).measured_position_m, reference[0]);
}

TEST(PositionSensor, NoiseHasZeroMeanAndTheConfiguredStandardDeviation) {
  constexpr int kSamples = 20000;
  constexpr double kSigmaM = 0.02;
  constexpr double kPositionM = 2.0;
  const std::vector<double> measured = measure_at_rest(noisy(kSigmaM), 0, kSamples, kPositionM);
  double sum = 0.0;
  double sum_squares = 0.0;
  int within_one_sigma = 0;
  for (double measured_m : measured) {
    const double noise_m = measured_m - kPositionM;
    sum += noise_m;
    sum_squares += noise_m * noise_m;
    within_one_sigma += std::abs(noise_m) < kSigmaM;
  }
  const double n = kSamples;
  const double mean_m = sum / n;
  const double std_m = std::sqrt((sum_squares - n * mean_m * mean_m) / (n - 1.0));
  EXPECT_LT(std::abs(mean_m), 3.0 * kSigmaM / std::sqrt(n)) << mean_m;
  EXPECT_NEAR(std_m, kSigmaM, 0.02 * kSigmaM);
  // Gaussian shape: P(|n| < sigma) = 0.6827, here within 3 standard errors (0.0033 each).
  EXPECT_NEAR(within_one_sigma / n, 0.6827, 0.01);
}

TEST(PositionSensor, StreamsAreUncorrelated) {
  constexpr int kSamples = 20000;
  const std::vector<double> a = measure_at_rest(noisy(1.0), 0, kSamples, 0.0);
  const std::vector<double> b = measure_at_rest(noisy(1.0), 1, kSamples, 0.0);
  double ab = 0.0;
  double aa = 0.0;
  double bb = 0.0;
  for (int k = 0; k < kSamples; ++k) {
    ab += a[k] * b[k];
    aa += a[k] * a[k];
    bb += b[k] * b[k];
  }
  // Sample correlation of two independent streams: standard error 1 / sqrt(N).
  EXPECT_LT(std::abs(ab / std::sqrt(aa * bb)), 4.0 / std::sqrt(double{kSamples}));
}

TEST(PositionSensor, GoldenNoiseForSeed1Stream0) {
  // Pinned from this implementation (mt19937_64 + splitmix64 seeding + Marsaglia polar with
  // std::log). A change here changes every recorded noisy run.
  constexpr double kGolden[] = {-0.65008936786993676, -1.9066320489404962, 1.4468610662001971};
  GaussianNoise noise(1, 0);
  for (double golden : kGolden) EXPECT_EQ(noise.next(), golden);
  // The sensor adds sigma n: with sigma = 1 at position 0 it reports n itself.
  PositionSensorModel sensor(noisy(1.0, 1), 0);
  for (double golden : kGolden) EXPECT_EQ(sensor.step({0.0}, kStepS).measured_position_m, golden);
}

TEST(PositionSensor, LowPassSpeedEstimateOfARampConvergesToTheSpeed) {
  constexpr double kSpeedMps = 0.75;
  constexpr double kTimeConstantS = 0.5;
  PositionSensorConfig config;
  config.speed_filter_time_constant_s = kTimeConstantS;
  PositionSensorModel sensor(config);
  const double decay = std::exp(-kStepS / kTimeConstantS);
  for (int k = 0; k <= 200; ++k) {
    const double position_m = 0.2 + kSpeedMps * kStepS * k;
    const double estimate_mps = sensor.step({position_m}, kStepS).estimated_speed_mps;
    // s_k = v (1 - exp(-k dt / T)) from s_0 = 0: the filter's step response.
    EXPECT_NEAR(estimate_mps, kSpeedMps * (1.0 - std::pow(decay, k)), 1e-9) << "step " << k;
    if (k * kStepS >= 10.0 * kTimeConstantS) {
      EXPECT_NEAR(estimate_mps, kSpeedMps, 1e-4 * kSpeedMps) << "step " << k;
    }
  }
  // Started at the right speed, the estimate stays there.
  config.initial_speed_mps = kSpeedMps;
  PositionSensorModel started(config);
  for (int k = 0; k < 20; ++k) {
    EXPECT_NEAR(started.step({kSpeedMps * kStepS * k}, kStepS).estimated_speed_mps, kSpeedMps,
                1e-12);
  }
}

TEST(PositionSensor, RefusesANonPositiveStep) {
  PositionSensorModel sensor(PositionSensorConfig{});
  EXPECT_THROW(sensor.step({0.0}, 0.0), std::invalid_argument);
  EXPECT_THROW(sensor.step({0.0}, -0.1), std::invalid_argument);
  EXPECT_THROW(sensor.step({0.0}, kNan), std::invalid_argument);
}

TEST(PositionSensorConfig, DefaultsAreValid) { EXPECT_EQ(PositionSensorConfig{}.validate(), ""); }

TEST(PositionSensorConfig, ValidateRefusesBadValuesNamingTheKey) {
  struct Case {
    std::string key;
    std::function<void(PositionSensorConfig&)> spoil;
  };
  const std::vector<Case> cases = {
      {"noise_std_m", [](auto& c) { c.noise_std_m = -0.01; }},
      {"noise_std_m", [](auto& c) { c.noise_std_m = kNan; }},
      {"noise_std_m", [](auto& c) { c.noise_std_m = kInf; }},
      {"resolution_m", [](auto& c) { c.resolution_m = -0.001; }},
      {"resolution_m", [](auto& c) { c.resolution_m = kNan; }},
      {"resolution_m", [](auto& c) { c.resolution_m = kInf; }},
      {"speed_filter_time_constant_s", [](auto& c) { c.speed_filter_time_constant_s = -0.1; }},
      {"speed_filter_time_constant_s", [](auto& c) { c.speed_filter_time_constant_s = kNan; }},
      {"speed_filter_time_constant_s", [](auto& c) { c.speed_filter_time_constant_s = kInf; }},
      {"initial_speed_mps", [](auto& c) { c.initial_speed_mps = kNan; }},
      {"initial_speed_mps", [](auto& c) { c.initial_speed_mps = -kInf; }},
  };
  for (const Case& bad : cases) {
    PositionSensorConfig config = noisy(0.01);
    config.resolution_m = 0.002;
    bad.spoil(config);
    const std::string problem = config.validate();
    EXPECT_EQ(problem.rfind(bad.key + ": ", 0), 0u)
        << "expected " << bad.key << ", got '" << problem << "'";
    try {
      PositionSensorModel sensor(config);
      ADD_FAILURE() << bad.key << ": the constructor accepted it";
    } catch (const std::invalid_argument& e) {
      EXPECT_EQ(std::string(e.what()), problem);
    }
  }
}

}  // namespace
}  // namespace cosim
