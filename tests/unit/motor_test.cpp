// PMDC motor models: the quasi-static torque line (eq. 4), its wheel form (eq. 3, 5, 6),
// cut-off, and the dynamic armature model that relaxes to the same line.
#include <gtest/gtest.h>

#include <cmath>

#include "motor/motor_model.hpp"
#include "test_helpers.hpp"

namespace cosim {
namespace {

using namespace cosim::test;

constexpr double kVolts = 6.0;

/// The Table 1 motor from a scenario text (the loader derives the shaft line and, for the
/// dynamic model, R, k_t, k_e).
MotorConfig motor_from_text(const std::string& model, double efficiency = 1.0) {
  const Scenario sc = parse_scenario(
      "scenario: motor-test\n"
      "drivetrain: { efficiency: " +
          std::to_string(efficiency) +
          " }\n"
          "motor:\n"
          "  model: " +
          model +
          "\n"
          "  max_tractive_force_n: 2.8\n"
          "  wheel_torque_slope_nm_per_mps: 0.0284\n",
      "motor-test.yaml");
  return sc.motor;
}

TEST(QuasiStaticMotor, TorqueFallsLinearlyWithShaftSpeed) {
  // Eq. 4: T_m = T_max - K omega.
  const MotorConfig config = paper_motor();
  const QuasiStaticMotor motor(config);
  for (double omega : {0.0, 100.0, 250.0, 500.0, 900.0}) {
    const MotorOutputs out = motor.evaluate({omega, kVolts});
    EXPECT_NEAR(out.shaft_torque_nm,
                config.stall_torque_nm - config.torque_slope_nm_per_radps * omega, 1e-15)
        << "omega " << omega;
    EXPECT_EQ(out.shaft_speed_radps, omega);
    EXPECT_EQ(out.voltage_v, kVolts);
  }
  EXPECT_EQ(motor.evaluate({0.0, kVolts}).shaft_torque_nm, config.stall_torque_nm);
}

TEST(QuasiStaticMotor, WheelFormGivesTable1TractiveForceAndSlopeAtTheWheel) {
  // Eq. 3, 5, 6: F_t = eta G T / r with omega = G v / r gives F_t = F_max - (K_m / r) v,
  // whatever the gear efficiency (the loader divides it out of the shaft line).
  for (double efficiency : {1.0, 0.8}) {
    DrivetrainConfig drivetrain = paper_drivetrain();
    drivetrain.efficiency = efficiency;
    const QuasiStaticMotor motor(motor_from_text("quasi_static", efficiency));
    auto force_at = [&](double v) {
      const double torque =
          motor.evaluate({shaft_speed_radps(drivetrain, v), kVolts}).shaft_torque_nm;
      return tractive_force_n(drivetrain, torque);
    };
    EXPECT_NEAR(force_at(0.0), kMaxTractiveForceN, 1e-12) << "eta " << efficiency;
    EXPECT_NEAR(force_at(0.5), kMaxTractiveForceN - kForceSlope * 0.5, 1e-12);
    EXPECT_NEAR((force_at(0.25) - force_at(1.25)) / 1.0, kForceSlope, 1e-12);
  }
}

TEST(QuasiStaticMotor, ShaftSpeedAndTractiveForceFollowTheGearTrain) {
  // Eq. 5: omega = G v / r; eq. 3: F_t = eta G T / r.
  DrivetrainConfig drivetrain = paper_drivetrain();
  drivetrain.efficiency = 0.9;
  EXPECT_DOUBLE_EQ(shaft_speed_radps(drivetrain, 1.0), kGearRatio / kWheelRadiusM);
  EXPECT_DOUBLE_EQ(tractive_force_n(drivetrain, 0.01), 0.9 * kGearRatio * 0.01 / kWheelRadiusM);
}

TEST(QuasiStaticMotor, GivesNoTorqueAndNoCurrentAfterCutOff) {
  // Eq. 4 holds only while supplied: at V = 0 the circuit is open.
  const QuasiStaticMotor motor(paper_motor());
  for (double omega : {0.0, 300.0}) {
    const MotorOutputs out = motor.evaluate({omega, 0.0});
    EXPECT_EQ(out.shaft_torque_nm, 0.0);
    EXPECT_EQ(out.current_a, 0.0);
    EXPECT_EQ(out.torque_speed_slope_nm_per_radps, 0.0);
    EXPECT_EQ(out.voltage_v, 0.0);
  }
}

TEST(QuasiStaticMotor, ReportsTorqueSpeedSlopeMinusKWhilePowered) {
  // dT/domega of eq. 4 is -K.
  const MotorConfig config = paper_motor();
  QuasiStaticMotor motor(config);
  EXPECT_EQ(motor.evaluate({123.0, kVolts}).torque_speed_slope_nm_per_radps,
            -config.torque_slope_nm_per_radps);
  EXPECT_EQ(motor.step({123.0, kVolts}, 0.2).torque_speed_slope_nm_per_radps,
            -config.torque_slope_nm_per_radps);
  EXPECT_TRUE(motor.direct_feedthrough());
}

TEST(QuasiStaticMotor, CurrentIsTorqueOverTheEquivalentTorqueConstant) {
  // k_t = K V / T_stall, so the stall current is V / R with R = k_t V / T_stall.
  const MotorConfig config = paper_motor();
  const QuasiStaticMotor motor(config);
  const double k_t = config.torque_slope_nm_per_radps * kVolts / config.stall_torque_nm;
  const MotorOutputs out = motor.evaluate({200.0, kVolts});
  EXPECT_NEAR(out.current_a, out.shaft_torque_nm / k_t, 1e-12);
}

TEST(DynamicMotor, FirstOutputIsZeroTorqueBecauseTheCurrentStartsAtZero) {
  DynamicMotor motor(motor_from_text("dynamic"));
  const MotorOutputs out = motor.step({0.0, kVolts}, 0.001);
  EXPECT_EQ(out.shaft_torque_nm, 0.0);
  EXPECT_EQ(out.current_a, 0.0);
  EXPECT_GT(motor.current_a(), 0.0);  // the current has started to rise for the next step
  EXPECT_FALSE(motor.direct_feedthrough());
}

TEST(DynamicMotor, CurrentRelaxesToTheSteadyStateOfTheQuasiStaticLine) {
  // L di/dt = V - R i - k_e omega settles where k_t i = T_max - K omega (eq. 4).
  const MotorConfig config = motor_from_text("dynamic");
  DynamicMotor dynamic(config);
  const QuasiStaticMotor quasi_static(config);
  const double omega = 250.0;
  const double time_constant_s = config.armature_inductance_h / config.armature_resistance_ohm;
  ASSERT_LT(time_constant_s, 0.01);
  MotorOutputs out;
  for (int i = 0; i < 1000; ++i) out = dynamic.step({omega, kVolts}, 0.001);  // 1 s >> L/R
  const MotorOutputs expected = quasi_static.evaluate({omega, kVolts});
  EXPECT_NEAR(out.shaft_torque_nm, expected.shaft_torque_nm,
              1e-12 * std::abs(expected.shaft_torque_nm));
  EXPECT_NEAR(out.current_a, expected.current_a, 1e-12 * std::abs(expected.current_a));
}

TEST(DynamicMotor, IsStableForAStepMuchLargerThanLOverR) {
  const MotorConfig config = motor_from_text("dynamic");
  const double step_s = 1000.0 * config.armature_inductance_h / config.armature_resistance_ohm;
  DynamicMotor dynamic(config);
  const QuasiStaticMotor quasi_static(config);
  const double steady = quasi_static.evaluate({100.0, kVolts}).shaft_torque_nm;
  dynamic.step({100.0, kVolts}, step_s);
  for (int i = 0; i < 20; ++i) {
    const MotorOutputs out = dynamic.step({100.0, kVolts}, step_s);
    EXPECT_NEAR(out.shaft_torque_nm, steady, 1e-12 * steady) << "step " << i;
  }
}

TEST(DynamicMotor, DropsToZeroCurrentAtCutOff) {
  DynamicMotor motor(motor_from_text("dynamic"));
  for (int i = 0; i < 50; ++i) motor.step({50.0, kVolts}, 0.001);
  ASSERT_GT(motor.current_a(), 0.0);
  const MotorOutputs out = motor.step({50.0, 0.0}, 0.001);
  EXPECT_EQ(out.shaft_torque_nm, 0.0);
  EXPECT_EQ(out.current_a, 0.0);
  EXPECT_EQ(motor.current_a(), 0.0);
  EXPECT_EQ(motor.step({50.0, 0.0}, 0.001).shaft_torque_nm, 0.0);
}

TEST(MakeMotor, PicksTheConfiguredModel) {
  MotorConfig config = motor_from_text("dynamic");
  EXPECT_NE(dynamic_cast<DynamicMotor*>(make_motor(config).get()), nullptr);
  config.model = MotorModelKind::quasi_static;
  EXPECT_NE(dynamic_cast<QuasiStaticMotor*>(make_motor(config).get()), nullptr);
}

}  // namespace
}  // namespace cosim
