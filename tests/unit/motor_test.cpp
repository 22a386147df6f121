// PMDC motor models: the quasi-static torque line (eq. 4), its wheel form (eq. 3, 5, 6),
// cut-off, and the dynamic armature model that relaxes to the same line.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "motor/motor_model.hpp"
#include "test_helpers.hpp"
#include "vehicle/vehicle_model.hpp"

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
  return first_motor(sc);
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

// ---------------------------------------------------------------------------------------
// The PWM stage between the supply (battery) and the armature.

/// The motors before the PWM stage, formula for formula: what every existing caller (no
/// duty set) must still get, bit for bit.
struct LegacyQuasiStatic {
  MotorConfig c;
  MotorOutputs step(double omega, double volts) const {
    MotorOutputs out;
    out.shaft_speed_radps = omega;
    out.voltage_v = volts;
    if (volts <= 0.0) return out;
    out.shaft_torque_nm =
        c.stall_torque_nm * (volts / c.rated_voltage_v) - c.torque_slope_nm_per_radps * omega;
    out.torque_speed_slope_nm_per_radps = -c.torque_slope_nm_per_radps;
    const double k_t = c.torque_constant_nm_per_a > 0.0
                           ? c.torque_constant_nm_per_a
                           : c.torque_slope_nm_per_radps * c.rated_voltage_v / c.stall_torque_nm;
    out.current_a = k_t > 0.0 ? out.shaft_torque_nm / k_t : 0.0;
    return out;
  }
};

struct LegacyDynamic {
  MotorConfig c;
  double i = 0.0;
  MotorOutputs step(double omega, double volts, double step_s) {
    MotorOutputs out;
    out.shaft_speed_radps = omega;
    out.voltage_v = volts;
    if (volts <= 0.0) {
      i = 0.0;
      return out;
    }
    out.current_a = i;
    out.shaft_torque_nm = c.torque_constant_nm_per_a * i;
    const double steady =
        (volts - c.back_emf_constant_v_per_radps * omega) / c.armature_resistance_ohm;
    const double decay = std::exp(-c.armature_resistance_ohm * step_s / c.armature_inductance_h);
    i = steady + (i - steady) * decay;
    return out;
  }
};

void expect_same_outputs(const MotorOutputs& a, const MotorOutputs& b, const std::string& where) {
  EXPECT_EQ(a.shaft_torque_nm, b.shaft_torque_nm) << where;
  EXPECT_EQ(a.shaft_speed_radps, b.shaft_speed_radps) << where;
  EXPECT_EQ(a.current_a, b.current_a) << where;
  EXPECT_EQ(a.voltage_v, b.voltage_v) << where;
  EXPECT_EQ(a.torque_speed_slope_nm_per_radps, b.torque_speed_slope_nm_per_radps) << where;
  EXPECT_EQ(std::signbit(a.shaft_torque_nm), std::signbit(b.shaft_torque_nm)) << where;
}

/// A supply and speed history with power on, a voltage change, cut-off and power on again.
struct HistoryStep {
  double omega, volts;
};
std::vector<HistoryStep> motor_history() {
  std::vector<HistoryStep> h;
  for (int n = 0; n < 120; ++n) {
    const double volts = n < 40 ? kVolts : (n < 70 ? 4.5 : (n < 90 ? 0.0 : kVolts));
    h.push_back({3.7 * n, volts});
  }
  return h;
}

TEST(MotorPwm, DutyOneIsBitIdenticalToNoDutyAndToTheMotorBeforeThePwmStage) {
  // duty * V with duty == 1 is exactly V: every output as before, and the supply current is
  // the armature current.
  for (const std::string model : {"quasi_static", "dynamic"}) {
    const MotorConfig config = motor_from_text(model);
    const std::unique_ptr<MotorModel> unset = make_motor(config);
    const std::unique_ptr<MotorModel> one = make_motor(config);
    const LegacyQuasiStatic legacy_qs{config};
    LegacyDynamic legacy_dyn{config};
    int n = 0;
    for (const HistoryStep& h : motor_history()) {
      MotorInputs with_duty{h.omega, h.volts};
      with_duty.duty = 1.0;
      const MotorOutputs a = unset->step({h.omega, h.volts}, 0.001);
      const MotorOutputs b = one->step(with_duty, 0.001);
      const MotorOutputs before = model == "dynamic" ? legacy_dyn.step(h.omega, h.volts, 0.001)
                                                     : legacy_qs.step(h.omega, h.volts);
      const std::string where = model + " step " + std::to_string(n++);
      expect_same_outputs(a, b, where);
      expect_same_outputs(a, before, where);
      EXPECT_EQ(a.supply_current_a, a.current_a) << where;
      EXPECT_EQ(b.supply_current_a, b.current_a) << where;
    }
  }
}

TEST(MotorPwm, HalfDutyHalvesTheAppliedVoltageAndTheSupplyCurrentAndBalancesThePower) {
  // Ideal PWM stage: V = d V_s, I_s = d i, so V_s I_s = V i at every step, for both models,
  // driving the Table 1 vehicle on the flat floor.
  for (const std::string model : {"quasi_static", "dynamic"}) {
    for (double duty : {0.5, 0.8}) {
      const std::unique_ptr<MotorModel> motor = make_motor(motor_from_text(model));
      VehicleModel vehicle(paper_vehicle(), paper_drivetrain());
      int powered_steps = 0;
      for (int n = 0; n < 100; ++n) {
        MotorInputs in{shaft_speed_radps(paper_drivetrain(), vehicle.velocity_mps()), kVolts};
        in.duty = duty;
        const MotorOutputs out = motor->step(in, 0.1);
        const std::string where =
            model + " duty " + std::to_string(duty) + " step " + std::to_string(n);
        if (duty == 0.5) {
          EXPECT_EQ(out.voltage_v, 0.5 * kVolts) << where;
          EXPECT_EQ(out.supply_current_a, 0.5 * out.current_a) << where;
        }
        const double supply_power = in.voltage_v * out.supply_current_a;
        const double armature_power = out.voltage_v * out.current_a;
        EXPECT_NEAR(supply_power, armature_power, 1e-12 * std::abs(armature_power)) << where;
        powered_steps += out.current_a != 0.0 ? 1 : 0;
        vehicle.step({out.shaft_torque_nm, out.torque_speed_slope_nm_per_radps, 0.0, kRolling},
                     0.1);
      }
      EXPECT_GE(powered_steps, 99) << model;  // the dynamic current starts at zero
      if (duty == 0.8) {
        EXPECT_GT(vehicle.velocity_mps(), 0.5) << model;
      }
    }
  }
}

TEST(MotorPwm, ZeroDutyAppliesNoVoltageAndOpensTheCircuitAsAtCutOff) {
  // d = 0: the armature sees 0 V, as after cut-off; duty is clamped into [0, 1].
  for (const std::string model : {"quasi_static", "dynamic"}) {
    const MotorConfig config = motor_from_text(model);
    const std::unique_ptr<MotorModel> pwm = make_motor(config);
    const std::unique_ptr<MotorModel> cut = make_motor(config);
    for (int n = 0; n < 50; ++n) {
      pwm->step({50.0, kVolts}, 0.001);
      cut->step({50.0, kVolts}, 0.001);
    }
    MotorInputs off{50.0, kVolts};
    off.duty = 0.0;
    for (int n = 0; n < 3; ++n) {
      const MotorOutputs a = pwm->step(off, 0.001);
      const MotorOutputs b = cut->step({50.0, 0.0}, 0.001);
      expect_same_outputs(a, b, model);
      EXPECT_EQ(a.voltage_v, 0.0);
      EXPECT_EQ(a.shaft_torque_nm, 0.0);
      EXPECT_EQ(a.current_a, 0.0);
      EXPECT_EQ(a.supply_current_a, 0.0);
    }
    if (model == "dynamic") {
      EXPECT_EQ(dynamic_cast<DynamicMotor&>(*pwm).current_a(), 0.0);
    }
  }
  EXPECT_EQ(clamp_duty(-0.25), 0.0);
  EXPECT_FALSE(std::signbit(clamp_duty(-0.0)));
  EXPECT_EQ(clamp_duty(std::nan("")), 0.0);
  EXPECT_EQ(clamp_duty(0.3), 0.3);
  EXPECT_EQ(clamp_duty(1.0), 1.0);
  EXPECT_EQ(clamp_duty(1.5), 1.0);
  const QuasiStaticMotor motor(paper_motor());
  MotorInputs over{100.0, kVolts};
  over.duty = 1.5;
  expect_same_outputs(motor.evaluate(over), motor.evaluate({100.0, kVolts}), "duty 1.5");
  MotorInputs under{100.0, kVolts};
  under.duty = -0.5;
  expect_same_outputs(motor.evaluate(under), motor.evaluate({100.0, 0.0}), "duty -0.5");
}

TEST(MotorPwm, DynamicTorqueAndCurrentAreStateNotTheSupplyVoltageOfTheSameStep) {
  // The armature current is state: the supply voltage of step k moves only the current of
  // step k + 1; the applied voltage follows it at once.
  const MotorConfig config = motor_from_text("dynamic");
  DynamicMotor a(config), b(config);
  MotorInputs in{120.0, kVolts};
  in.duty = 0.7;
  for (int n = 0; n < 20; ++n) {
    a.step(in, 0.0005);
    b.step(in, 0.0005);
  }
  MotorInputs sagged = in;
  sagged.voltage_v = 4.5;  // the battery sags at step k, for motor b only
  const MotorOutputs out_a = a.step(in, 0.0005);
  const MotorOutputs out_b = b.step(sagged, 0.0005);
  ASSERT_NE(out_a.current_a, 0.0);
  EXPECT_EQ(out_a.shaft_torque_nm, out_b.shaft_torque_nm);
  EXPECT_EQ(out_a.current_a, out_b.current_a);
  EXPECT_EQ(out_a.supply_current_a, out_b.supply_current_a);
  EXPECT_EQ(out_a.torque_speed_slope_nm_per_radps, out_b.torque_speed_slope_nm_per_radps);
  EXPECT_EQ(out_a.voltage_v, 0.7 * kVolts);
  EXPECT_EQ(out_b.voltage_v, 0.7 * 4.5);
  // The next state did follow it.
  EXPECT_GT(a.step(in, 0.0005).current_a, b.step(in, 0.0005).current_a);
  EXPECT_FALSE(a.direct_feedthrough());
}

TEST(MotorPwm, QuasiStaticAtDutyDIsTheMotorAtSupplyDTimesV) {
  // Eq. 4 with V = d V_s: the torque and current follow the applied voltage directly.
  const QuasiStaticMotor motor(paper_motor());
  for (double duty : {0.0, 0.1, 0.25, 0.5, 0.8, 1.0}) {
    for (double omega : {0.0, 100.0, 400.0, 900.0}) {
      MotorInputs pwm{omega, kVolts};
      pwm.duty = duty;
      const MotorOutputs a = motor.evaluate(pwm);
      const MotorOutputs b = motor.evaluate({omega, duty * kVolts});
      expect_same_outputs(a, b, "duty " + std::to_string(duty) + " omega " + std::to_string(omega));
      EXPECT_EQ(a.supply_current_a, duty * b.current_a);
    }
  }
  EXPECT_TRUE(motor.direct_feedthrough());
}

TEST(MotorPwm, SupplyCurrentAheadOfTheStepIsWhatTheStepReports) {
  // What the participant publishes before the step's other inputs are in must be what the
  // step then reports, for every kind of input and both supply modes.
  for (const std::string model : {"quasi_static", "dynamic"}) {
    for (const bool known_ahead : {true, false}) {
      const std::unique_ptr<MotorModel> motor = make_motor(motor_from_text(model));
      int n = 0;
      for (double volts : {6.0, 7.2, 0.0, 5.0, -1.0, 6.5}) {
        for (double duty : {1.0, 0.6, 0.0, 0.35}) {
          MotorInputs in{120.0 + n, volts};
          in.duty = duty;
          in.supply_known_ahead = known_ahead;
          const double ahead = motor->supply_current_a(in);
          const MotorOutputs out = motor->step(in, 0.001);
          EXPECT_EQ(ahead, out.supply_current_a)
              << model << " known_ahead " << known_ahead << " step " << n;
          ++n;
        }
      }
    }
  }
}

TEST(DynamicMotor, OnAConnectedSupplyTheCircuitOpensFromTheStepAfterTheCutOff) {
  // The current is state: a supply at 0 V read from a connection cannot zero the current
  // of the same step (that would make battery -> motor -> battery an algebraic loop).
  DynamicMotor motor(motor_from_text("dynamic"));
  MotorInputs on{50.0, kVolts};
  on.supply_known_ahead = false;
  for (int i = 0; i < 50; ++i) motor.step(on, 0.001);
  const double present = motor.current_a();
  ASSERT_GT(present, 0.0);
  MotorInputs off{50.0, 0.0};
  off.supply_known_ahead = false;
  off.duty = 0.5;
  const MotorOutputs cut = motor.step(off, 0.001);
  EXPECT_EQ(cut.current_a, present);
  EXPECT_EQ(cut.supply_current_a, 0.5 * present);
  EXPECT_EQ(cut.voltage_v, 0.0);
  EXPECT_EQ(motor.current_a(), 0.0);
  const MotorOutputs after = motor.step(off, 0.001);
  EXPECT_EQ(after.current_a, 0.0);
  EXPECT_EQ(after.shaft_torque_nm, 0.0);
  EXPECT_EQ(after.supply_current_a, 0.0);
}

TEST(MakeMotor, PicksTheConfiguredModel) {
  MotorConfig config = motor_from_text("dynamic");
  EXPECT_NE(dynamic_cast<DynamicMotor*>(make_motor(config).get()), nullptr);
  config.model = MotorModelKind::quasi_static;
  EXPECT_NE(dynamic_cast<QuasiStaticMotor*>(make_motor(config).get()), nullptr);
}

}  // namespace
}  // namespace cosim
