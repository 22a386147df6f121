// Speed controller: the PI law with output limits, conditional-integration anti-windup and
// the target-speed profile; closed loop against a first-order plant.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "cosim/sim_time.hpp"
#include "speed_controller/speed_controller_model.hpp"

namespace cosim {
namespace {

constexpr SimTimeNs kPeriodNs = 10'000'000;
const double kStepS = to_seconds(kPeriodNs);
constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

SpeedControllerConfig constant_target(double speed_mps) {
  SpeedControllerConfig config;
  config.profile_time_s = {0.0};
  config.profile_speed_mps = {speed_mps};
  return config;
}

/// Time of controller step k.
double time_s(Step k) { return to_seconds(k * kPeriodNs); }

/// The test plant: v' = (g duty - v) / tau. With the duty held over a step the exact
/// solution is v_k+1 = g duty + (v_k - g duty) exp(-dt / tau).
struct FirstOrderPlant {
  double gain_mps_per_duty = 2.0;  ///< g: steady speed at full duty
  double time_constant_s = 0.5;    ///< tau
  double speed_mps = 0.0;

  void advance(double duty, double step_s) {
    const double steady_mps = gain_mps_per_duty * duty;
    speed_mps = steady_mps + (speed_mps - steady_mps) * std::exp(-step_s / time_constant_s);
  }
};

TEST(SpeedController, ProportionalOnlyGivesClampedGainTimesError) {
  SpeedControllerConfig config = constant_target(2.0);
  config.proportional_gain = 0.4;
  SpeedControllerModel controller(config);
  EXPECT_TRUE(controller.direct_feedthrough());
  // Errors 3 .. -3: duty = clamp(Kp e, 0, 1), saturating at both ends.
  for (double measured_mps : {-1.0, 0.0, 0.5, 1.2, 2.0, 2.5, 5.0}) {
    const SpeedControllerOutputs out = controller.step({measured_mps}, 0.0, kStepS);
    const double error_mps = 2.0 - measured_mps;
    EXPECT_EQ(out.target_speed_mps, 2.0);
    EXPECT_EQ(out.error_mps, error_mps);
    EXPECT_DOUBLE_EQ(out.duty, std::clamp(0.4 * error_mps, 0.0, 1.0)) << measured_mps;
    EXPECT_EQ(out.integral, 0.0);  // Ki = 0: the integrator never moves
  }
  EXPECT_EQ(controller.step({-1.0}, 0.0, kStepS).duty, 1.0);
  EXPECT_EQ(controller.step({5.0}, 0.0, kStepS).duty, 0.0);

  // Narrower limits and a feed-forward duty: duty = clamp(Kp e + d_ff, min, max).
  config.duty_min = 0.2;
  config.duty_max = 0.8;
  config.feedforward_duty = 0.3;
  SpeedControllerModel limited(config);
  for (double measured_mps : {-1.0, 0.0, 1.0, 2.0, 2.5, 5.0}) {
    const double error_mps = 2.0 - measured_mps;
    EXPECT_DOUBLE_EQ(limited.step({measured_mps}, 0.0, kStepS).duty,
                     std::clamp(0.4 * error_mps + 0.3, 0.2, 0.8))
        << measured_mps;
  }
  EXPECT_EQ(limited.step({-1.0}, 0.0, kStepS).duty, 0.8);
  EXPECT_EQ(limited.step({5.0}, 0.0, kStepS).duty, 0.2);
}

TEST(SpeedController, IntegralAccumulatesGainTimesStepTimesError) {
  SpeedControllerConfig config = constant_target(1.0);
  config.integral_gain = 0.5;
  config.initial_integral = 0.1;
  SpeedControllerModel controller(config);
  // I_k+1 = I_k + Ki dt e_k; the outputs report I_k, and with Kp = 0 the duty is I_k.
  double expected_integral = 0.1;
  for (double measured_mps : {0.8, 0.9, 0.6, 1.1, 0.7}) {
    const SpeedControllerOutputs out = controller.step({measured_mps}, 0.0, kStepS);
    EXPECT_NEAR(out.integral, expected_integral, 1e-15);
    EXPECT_NEAR(out.duty, expected_integral, 1e-15);
    expected_integral += 0.5 * kStepS * (1.0 - measured_mps);
    EXPECT_NEAR(controller.integral(), expected_integral, 1e-15);
  }
  // A constant error e over N steps adds N Ki dt e.
  const double start = controller.integral();
  for (int k = 0; k < 100; ++k) controller.step({0.8}, 0.0, kStepS);
  EXPECT_NEAR(controller.integral(), start + 100 * 0.5 * kStepS * 0.2, 1e-13);
}

TEST(SpeedController, AntiWindupLeavesUpperSaturationWhenTheErrorChangesSign) {
  SpeedControllerConfig config = constant_target(2.0);
  config.proportional_gain = 0.2;
  config.integral_gain = 1.0;
  config.feedforward_duty = 0.5;
  SpeedControllerModel controller(config);
  // The textbook controller without anti-windup, for comparison.
  double naive_integral = 0.0;
  auto naive_step = [&](double measured_mps) {
    const double error_mps = 2.0 - measured_mps;
    const double duty = std::clamp(0.2 * error_mps + naive_integral + 0.5, 0.0, 1.0);
    naive_integral += 1.0 * kStepS * error_mps;
    return duty;
  };

  // 5 s stalled (e = 2 m/s): u = 0.4 + I + 0.5 reaches 1 after a few steps and stays there.
  for (Step k = 0; k < 500; ++k) {
    const SpeedControllerOutputs out = controller.step({0.0}, time_s(k), kStepS);
    naive_step(0.0);
    if (k >= 10) {
      EXPECT_EQ(out.duty, 1.0) << "step " << k;
    }
  }
  // The integrator stopped at the limit (within one step's growth, Ki dt e = 0.02) ...
  EXPECT_LE(controller.integral(), 0.1 + 0.02);
  // ... while the naive one wound up to Ki * 5 s * 2 m/s = 10.
  EXPECT_NEAR(naive_integral, 10.0, 1e-9);

  // The speed overshoots the target by 0.1 m/s: the error changes sign.
  const SpeedControllerOutputs first = controller.step({2.1}, time_s(500), kStepS);
  EXPECT_LT(first.error_mps, 0.0);
  EXPECT_LT(first.duty, 1.0);  // out of saturation at once
  EXPECT_NEAR(first.duty, 0.2 * -0.1 + first.integral + 0.5, 1e-15);
  EXPECT_EQ(naive_step(2.1), 1.0);  // the naive controller stays saturated ...
  for (Step k = 501; k < 600; ++k) {
    EXPECT_LT(controller.step({2.1}, time_s(k), kStepS).duty, 1.0) << "step " << k;
    EXPECT_EQ(naive_step(2.1), 1.0) << "step " << k;  // ... for (10 - 0.48) / 0.001 steps
  }
}

TEST(SpeedController, AntiWindupLeavesLowerSaturationWhenTheErrorChangesSign) {
  SpeedControllerConfig config = constant_target(1.0);
  config.proportional_gain = 0.2;
  config.integral_gain = 1.0;
  config.initial_integral = 0.8;
  SpeedControllerModel controller(config);
  double naive_integral = 0.8;
  auto naive_step = [&](double measured_mps) {
    const double error_mps = 1.0 - measured_mps;
    const double duty = std::clamp(0.2 * error_mps + naive_integral, 0.0, 1.0);
    naive_integral += 1.0 * kStepS * error_mps;
    return duty;
  };
  // Far too fast (e = -2 m/s) for 5 s: u = -0.4 + I falls by 0.02 a step to the limit 0,
  // where the integrator stops.
  for (Step k = 0; k < 500; ++k) {
    const SpeedControllerOutputs out = controller.step({3.0}, time_s(k), kStepS);
    naive_step(3.0);
    if (k >= 25) {
      EXPECT_EQ(out.duty, 0.0) << "step " << k;
    }
  }
  EXPECT_GE(controller.integral(), 0.4 - 0.02);
  EXPECT_NEAR(naive_integral, 0.8 - 10.0, 1e-9);
  // Slightly too slow: the duty rises off the lower limit at once; the naive one stays at 0.
  const SpeedControllerOutputs out = controller.step({0.9}, time_s(500), kStepS);
  EXPECT_GT(out.error_mps, 0.0);
  EXPECT_GT(out.duty, 0.0);
  EXPECT_EQ(naive_step(0.9), 0.0);
}

TEST(SpeedController, ProfileInterpolatesLinearlyAndHoldsItsEnds) {
  SpeedControllerConfig config;
  config.profile_time_s = {1.0, 3.0, 4.0};
  config.profile_speed_mps = {0.5, 1.5, 1.0};
  const SpeedControllerModel controller(config);
  EXPECT_EQ(controller.target_speed_mps(0.0), 0.5);  // before the first point
  EXPECT_EQ(controller.target_speed_mps(1.0), 0.5);
  EXPECT_DOUBLE_EQ(controller.target_speed_mps(1.5), 0.75);
  EXPECT_DOUBLE_EQ(controller.target_speed_mps(2.0), 1.0);
  EXPECT_EQ(controller.target_speed_mps(3.0), 1.5);
  EXPECT_DOUBLE_EQ(controller.target_speed_mps(3.5), 1.25);
  EXPECT_EQ(controller.target_speed_mps(4.0), 1.0);
  EXPECT_EQ(controller.target_speed_mps(100.0), 1.0);  // after the last point
}

TEST(SpeedController, ProfileHoldIsStepwise) {
  SpeedControllerConfig config;
  config.profile_time_s = {1.0, 3.0, 4.0};
  config.profile_speed_mps = {0.5, 1.5, 1.0};
  config.profile_interpolation = ProfileInterpolation::hold;
  const SpeedControllerModel controller(config);
  EXPECT_EQ(controller.target_speed_mps(0.0), 0.5);
  EXPECT_EQ(controller.target_speed_mps(1.0), 0.5);
  EXPECT_EQ(controller.target_speed_mps(2.0), 0.5);
  EXPECT_EQ(controller.target_speed_mps(2.999), 0.5);
  EXPECT_EQ(controller.target_speed_mps(3.0), 1.5);
  EXPECT_EQ(controller.target_speed_mps(3.5), 1.5);
  EXPECT_EQ(controller.target_speed_mps(4.0), 1.0);
  EXPECT_EQ(controller.target_speed_mps(100.0), 1.0);
}

TEST(SpeedController, SinglePointProfileIsConstantAndStepReportsTheTarget) {
  SpeedControllerConfig config;
  config.profile_time_s = {2.0};
  config.profile_speed_mps = {0.7};
  SpeedControllerModel controller(config);
  for (double t : {0.0, 2.0, 5.0}) EXPECT_EQ(controller.target_speed_mps(t), 0.7);

  config.profile_time_s = {0.0, 1.0};
  config.profile_speed_mps = {0.0, 1.0};
  SpeedControllerModel ramp(config);
  EXPECT_DOUBLE_EQ(ramp.step({0.0}, 0.25, kStepS).target_speed_mps, 0.25);
  EXPECT_DOUBLE_EQ(ramp.step({0.0}, 0.25, kStepS).error_mps, 0.25);
}

/// Runs the controller against the plant for `steps` steps; returns the first time after
/// which the speed stays within 1 % of the target to the end (or a negative value), and
/// leaves the final plant state and controller outputs.
double closed_loop(SpeedControllerModel& controller, FirstOrderPlant& plant, Step steps,
                   SpeedControllerOutputs& last) {
  double settled_since_s = -1.0;
  for (Step k = 0; k < steps; ++k) {
    last = controller.step({plant.speed_mps}, time_s(k), kStepS);
    EXPECT_GE(last.duty, 0.0);
    EXPECT_LE(last.duty, 1.0);
    const bool within = std::abs(last.error_mps) <= 0.01 * std::abs(last.target_speed_mps);
    if (!within) {
      settled_since_s = -1.0;
    } else if (settled_since_s < 0.0) {
      settled_since_s = time_s(k);
    }
    plant.advance(last.duty, kStepS);
  }
  return settled_since_s;
}

TEST(SpeedController, ClosedLoopFollowsARampAndHoldsTheTargetWithoutSteadyStateError) {
  // Target: ramp 0 -> 1.2 m/s over 2 s, then hold. Plant: g = 2 m/s, tau = 0.5 s.
  SpeedControllerConfig config;
  config.proportional_gain = 0.8;
  config.integral_gain = 2.0;
  config.profile_time_s = {0.0, 2.0};
  config.profile_speed_mps = {0.0, 1.2};
  SpeedControllerModel controller(config);
  FirstOrderPlant plant;
  SpeedControllerOutputs last;
  const double settled_since_s = closed_loop(controller, plant, 3000, last);  // 30 s
  EXPECT_GE(settled_since_s, 0.0);
  EXPECT_LT(settled_since_s, 5.0);
  // Zero steady-state error: the integrator alone holds the duty v / g = 1.2 / 2.
  EXPECT_NEAR(last.error_mps, 0.0, 1e-9);
  EXPECT_NEAR(plant.speed_mps, 1.2, 1e-9);
  EXPECT_NEAR(last.integral, 0.6, 1e-9);
  EXPECT_NEAR(last.duty, 0.6, 1e-9);
}

TEST(SpeedController, ClosedLoopThroughSaturationReachesAStepTarget) {
  // A step to 1.8 m/s (duty 0.9) with a high gain: the duty starts saturated at 1.
  SpeedControllerConfig config = constant_target(1.8);
  config.proportional_gain = 2.0;
  config.integral_gain = 4.0;
  SpeedControllerModel controller(config);
  FirstOrderPlant plant;
  SpeedControllerOutputs first = controller.step({plant.speed_mps}, 0.0, kStepS);
  EXPECT_EQ(first.duty, 1.0);
  plant.advance(first.duty, kStepS);
  double peak_mps = plant.speed_mps;
  for (Step k = 1; k < 3000; ++k) {
    const SpeedControllerOutputs out = controller.step({plant.speed_mps}, time_s(k), kStepS);
    plant.advance(out.duty, kStepS);
    peak_mps = std::max(peak_mps, plant.speed_mps);
    if (time_s(k) >= 5.0) {
      EXPECT_NEAR(plant.speed_mps, 1.8, 0.018) << "at " << time_s(k) << " s";
    }
  }
  EXPECT_NEAR(plant.speed_mps, 1.8, 1e-9);
  EXPECT_NEAR(controller.integral(), 0.9, 1e-9);

  // Anti-windup keeps the overshoot within 1 %; without it the wound-up integrator
  // overshoots by more than 5 %.
  EXPECT_LT(peak_mps, 1.8 * 1.01);
  FirstOrderPlant naive_plant;
  double naive_integral = 0.0;
  double naive_peak_mps = 0.0;
  for (Step k = 0; k < 3000; ++k) {
    const double error_mps = 1.8 - naive_plant.speed_mps;
    naive_plant.advance(std::clamp(2.0 * error_mps + naive_integral, 0.0, 1.0), kStepS);
    naive_integral += 4.0 * kStepS * error_mps;
    naive_peak_mps = std::max(naive_peak_mps, naive_plant.speed_mps);
  }
  EXPECT_GT(naive_peak_mps, 1.8 * 1.05);
}

TEST(SpeedControllerConfig, DefaultsAreValid) { EXPECT_EQ(SpeedControllerConfig{}.validate(), ""); }

TEST(SpeedControllerConfig, ValidateRefusesEachBadKey) {
  struct Case {
    std::string key;
    std::function<void(SpeedControllerConfig&)> spoil;
  };
  const std::vector<Case> cases = {
      {"proportional_gain", [](auto& c) { c.proportional_gain = -0.1; }},
      {"proportional_gain", [](auto& c) { c.proportional_gain = kNan; }},
      {"proportional_gain", [](auto& c) { c.proportional_gain = kInf; }},
      {"integral_gain", [](auto& c) { c.integral_gain = -1.0; }},
      {"integral_gain", [](auto& c) { c.integral_gain = kNan; }},
      {"duty_min", [](auto& c) { c.duty_min = -0.1; }},
      {"duty_min", [](auto& c) { c.duty_min = kNan; }},
      {"duty_min", [](auto& c) { c.duty_min = 1.5; }},
      {"duty_max", [](auto& c) { c.duty_max = 1.1; }},
      {"duty_max", [](auto& c) { c.duty_max = kNan; }},
      {"duty_max", [](auto& c) { c.duty_min = c.duty_max = 0.5; }},
      {"duty_max",
       [](auto& c) {
         c.duty_min = 0.6;
         c.duty_max = 0.4;
       }},
      {"feedforward_duty", [](auto& c) { c.feedforward_duty = -0.1; }},
      {"feedforward_duty", [](auto& c) { c.feedforward_duty = 1.1; }},
      {"feedforward_duty", [](auto& c) { c.feedforward_duty = kNan; }},
      {"profile_time_s",
       [](auto& c) {
         c.profile_time_s = {};
         c.profile_speed_mps = {};
       }},
      {"profile_time_s", [](auto& c) { c.profile_time_s = {-1.0}; }},
      {"profile_time_s", [](auto& c) { c.profile_time_s = {kNan}; }},
      {"profile_time_s",
       [](auto& c) {
         c.profile_time_s = {0.0, kInf};
         c.profile_speed_mps = {0.0, 1.0};
       }},
      {"profile_time_s",
       [](auto& c) {
         c.profile_time_s = {0.0, 0.0};
         c.profile_speed_mps = {0.0, 1.0};
       }},
      {"profile_time_s",
       [](auto& c) {
         c.profile_time_s = {0.0, 2.0, 1.0};
         c.profile_speed_mps = {0.0, 1.0, 1.0};
       }},
      {"profile_speed_mps",
       [](auto& c) {
         c.profile_speed_mps = {0.0, 1.0};
       }},
      {"profile_speed_mps", [](auto& c) { c.profile_speed_mps = {}; }},
      {"profile_speed_mps", [](auto& c) { c.profile_speed_mps = {kNan}; }},
      {"profile_speed_mps", [](auto& c) { c.profile_speed_mps = {-kInf}; }},
      {"profile_interpolation",
       [](auto& c) { c.profile_interpolation = static_cast<ProfileInterpolation>(7); }},
      {"initial_integral", [](auto& c) { c.initial_integral = kNan; }},
      {"initial_integral", [](auto& c) { c.initial_integral = kInf; }},
  };
  for (const Case& bad : cases) {
    SpeedControllerConfig config;
    config.proportional_gain = 0.5;
    config.integral_gain = 1.0;
    bad.spoil(config);
    const std::string problem = config.validate();
    EXPECT_EQ(problem.rfind(bad.key + ": ", 0), 0u)
        << "expected " << bad.key << ", got '" << problem << "'";
    try {
      SpeedControllerModel controller(config);
      ADD_FAILURE() << bad.key << ": the constructor accepted it";
    } catch (const std::invalid_argument& e) {
      EXPECT_EQ(std::string(e.what()), problem);
    }
  }
}

}  // namespace
}  // namespace cosim
