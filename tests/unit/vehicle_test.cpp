// Longitudinal vehicle dynamics: the forces (eq. 7-10), the acceleration (eq. 16, 22, 23),
// the Euler scheme (eq. 19-20) and RK4 against the closed-form solution, the stop after
// cut-off and static friction at rest.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "motor/motor_model.hpp"
#include "test_helpers.hpp"
#include "vehicle/vehicle_model.hpp"

namespace cosim {
namespace {

using namespace cosim::test;

constexpr double kVolts = 6.0;

/// The inputs of one step: the motor's torque and slope at the vehicle's present speed
/// (as the motor participant computes them) and the floor.
VehicleInputs powered_inputs(const VehicleModel& vehicle, double slope_rad) {
  const QuasiStaticMotor motor(paper_motor());
  const MotorOutputs m =
      motor.evaluate({shaft_speed_radps(paper_drivetrain(), vehicle.velocity_mps()), kVolts});
  return {m.shaft_torque_nm, m.torque_speed_slope_nm_per_radps, slope_rad, kRolling};
}

VehicleInputs coasting_inputs(double slope_rad) { return {0.0, 0.0, slope_rad, kRolling}; }

/// The vehicle after running powered on the flat floor from rest for 5 s in steps of `h`.
VehicleModel after_5s(Integrator integrator, double h) {
  VehicleModel vehicle(paper_vehicle(integrator), paper_drivetrain());
  const long steps = std::lround(5.0 / h);
  for (long n = 0; n < steps; ++n) vehicle.step(powered_inputs(vehicle, 0.0), h);
  return vehicle;
}

/// |v_h(5 s) - v(5 s)| for a step of h.
double error_at_5s(Integrator integrator, double h) {
  return std::abs(after_5s(integrator, h).velocity_mps() - exact_speed(0.0, 5.0));
}

// ---------------------------------------------------------------------------------------
// Forces.

TEST(VehicleForces, RollingResistanceIsMuMgCosPhiAgainstTheMotion) {
  // Eq. 7: F_r = mu_r m g cos(phi), opposing the speed.
  const VehicleModel forward(paper_vehicle(Integrator::euler, 0.5), paper_drivetrain());
  EXPECT_NEAR(forward.forces(coasting_inputs(kSlopeRad)).rolling_resistance_n,
              kRolling * kMassKg * kGravity * std::cos(kSlopeRad), 1e-15);
  EXPECT_NEAR(forward.forces(coasting_inputs(0.0)).rolling_resistance_n, 1.600992, 1e-12);
  const VehicleModel backward(paper_vehicle(Integrator::euler, -0.5), paper_drivetrain());
  EXPECT_NEAR(backward.forces(coasting_inputs(0.0)).rolling_resistance_n, -1.600992, 1e-12);
}

TEST(VehicleForces, AerodynamicDragIsHalfRhoAfCdVSquaredAgainstTheMotion) {
  // Eq. 8: F_ad = 1/2 rho A_f C_d v^2; zero by default as in the paper (section 3.3).
  const VehicleModel default_vehicle(paper_vehicle(Integrator::euler, 2.0), paper_drivetrain());
  EXPECT_EQ(default_vehicle.forces(coasting_inputs(0.0)).aero_drag_n, 0.0);

  VehicleConfig config = paper_vehicle(Integrator::euler, 2.0);
  config.frontal_area_m2 = 0.5;
  config.drag_coefficient = 0.8;
  const double drag = 0.5 * 1.2 * 0.5 * 0.8 * 2.0 * 2.0;
  const VehicleModel forward(config, paper_drivetrain());
  const VehicleForces f = forward.forces(coasting_inputs(0.0));
  EXPECT_NEAR(f.aero_drag_n, drag, 1e-15);
  EXPECT_NEAR(f.acceleration_mps2, (-f.rolling_resistance_n - drag) / kMassKg, 1e-15);
  config.initial_velocity_mps = -2.0;
  const VehicleModel backward(config, paper_drivetrain());
  EXPECT_NEAR(backward.forces(coasting_inputs(0.0)).aero_drag_n, -drag, 1e-15);
}

TEST(VehicleForces, GradeForceIsMgSinPhiPositiveUphillNegativeDownhill) {
  // Eq. 9: F_g = m g sin(phi); downslope it helps the motion.
  const VehicleModel vehicle(paper_vehicle(Integrator::euler, 0.5), paper_drivetrain());
  const double grade = kMassKg * kGravity * std::sin(kSlopeRad);
  EXPECT_NEAR(vehicle.forces(coasting_inputs(kSlopeRad)).grade_resistance_n, grade, 1e-15);
  EXPECT_NEAR(vehicle.forces(coasting_inputs(-kSlopeRad)).grade_resistance_n, -grade, 1e-15);
  EXPECT_EQ(vehicle.forces(coasting_inputs(0.0)).grade_resistance_n, 0.0);
  EXPECT_NEAR(grade, 0.6161, 1e-4);
}

TEST(VehicleForces, AccelerationFollowsEquations22And16And23) {
  // Eq. 16: a = F_max/m - (K_m/r) v / m - mu g cos(phi) - g sin(phi); eq. 22 is phi = 0,
  // eq. 23 the downslope (+ g sin|phi|). Eq. 10/21: F_a = m a.
  const double v = 0.4;
  const VehicleModel vehicle(paper_vehicle(Integrator::euler, v), paper_drivetrain());
  const double motor_part = (kMaxTractiveForceN - kForceSlope * v) / kMassKg;
  const double c = std::cos(kSlopeRad), s = std::sin(kSlopeRad);
  const double flat = motor_part - kRolling * kGravity;                     // eq. 22
  const double up = motor_part - kRolling * kGravity * c - kGravity * s;    // eq. 16
  const double down = motor_part - kRolling * kGravity * c + kGravity * s;  // eq. 23
  const struct {
    double slope_rad, expected;
  } cases[] = {{0.0, flat}, {kSlopeRad, up}, {-kSlopeRad, down}};
  for (const auto& k : cases) {
    const VehicleForces f = vehicle.forces(powered_inputs(vehicle, k.slope_rad));
    EXPECT_NEAR(f.tractive_force_n, kMaxTractiveForceN - kForceSlope * v, 1e-12);
    EXPECT_NEAR(f.acceleration_mps2, k.expected, 1e-12) << "slope " << k.slope_rad;
    EXPECT_NEAR(f.inertia_force_n, kMassKg * f.acceleration_mps2, 1e-15);
  }
}

// ---------------------------------------------------------------------------------------
// Integration.

TEST(EulerVehicle, OneStepIsEquations19And20) {
  // Eq. 19: V_{n+1} = V_n + (K_up - K_v V_n) dt; eq. 20: S_{n+1} = S_n + V_n dt.
  VehicleConfig config = paper_vehicle(Integrator::euler, 0.3);
  config.initial_position_m = 1.5;
  VehicleModel vehicle(config, paper_drivetrain());
  const double h = 0.2;
  const double k_up = kMaxTractiveForceN / kMassKg - kRolling * kGravity;
  const double k_v = kForceSlope / kMassKg;
  const VehicleStepOutputs out = vehicle.step(powered_inputs(vehicle, 0.0), h);
  EXPECT_EQ(out.velocity_mps, 0.3);
  EXPECT_EQ(out.position_m, 1.5);
  EXPECT_LT(out.stop_fraction, 0.0);
  EXPECT_NEAR(vehicle.velocity_mps(), 0.3 + (k_up - k_v * 0.3) * h, 1e-12);
  EXPECT_EQ(vehicle.position_m(), 1.5 + 0.3 * h);
}

TEST(EulerVehicle, NStepsAreTheClosedFormGeometricSequence) {
  // Eq. 19 repeated from rest: v_n = v_max (1 - (1 - h/tau)^n), on every floor.
  const double h = 0.2;
  for (double slope : {0.0, kSlopeRad, -kSlopeRad}) {
    VehicleModel vehicle(paper_vehicle(Integrator::euler), paper_drivetrain());
    double position = 0.0;
    for (int n = 1; n <= 50; ++n) {
      const double previous = vehicle.velocity_mps();
      vehicle.step(powered_inputs(vehicle, slope), h);
      position += previous * h;  // eq. 20
      EXPECT_NEAR(vehicle.velocity_mps(), top_speed(slope) * (1.0 - std::pow(1.0 - h / kTau, n)),
                  1e-12)
          << "slope " << slope << " step " << n;
      EXPECT_NEAR(vehicle.position_m(), position, 1e-12);
    }
  }
  EXPECT_NEAR(top_speed(0.0), 1.0132, 1e-4);
  EXPECT_NEAR(top_speed(kSlopeRad), 0.494, 1e-3);
  EXPECT_NEAR(top_speed(-kSlopeRad), 1.536, 1e-3);
  EXPECT_NEAR(kTau, 1.014, 1e-3);
}

TEST(EulerVehicle, ErrorHalvesWhenTheStepHalves) {
  // First order: the error at t = 5 s against v(t) = v_max (1 - exp(-t/tau)).
  const double coarse = error_at_5s(Integrator::euler, 0.1);
  const double fine = error_at_5s(Integrator::euler, 0.05);
  EXPECT_GT(coarse / fine, 1.8);
  EXPECT_LT(coarse / fine, 2.2);
}

TEST(Rk4Vehicle, ConvergesToTheClosedFormAtFourthOrder) {
  // With the motor's slope continued inside the step, RK4 integrates eq. 16 itself: the
  // error at t = 5 s shrinks about 16x when the step halves.
  const double coarse = error_at_5s(Integrator::rk4, 0.1);
  const double fine = error_at_5s(Integrator::rk4, 0.05);
  EXPECT_LT(coarse, 1e-6);
  EXPECT_GT(coarse / fine, 14.0);
  EXPECT_LT(coarse / fine, 18.0);
  // And the distance: x(t) = v_max (t - tau (1 - exp(-t/tau))).
  const VehicleModel vehicle = after_5s(Integrator::rk4, 0.01);
  EXPECT_NEAR(vehicle.velocity_mps(), exact_speed(0.0, 5.0), 1e-9);
  EXPECT_NEAR(vehicle.position_m(), top_speed(0.0) * (5.0 - kTau * (1.0 - std::exp(-5.0 / kTau))),
              1e-9);
}

// ---------------------------------------------------------------------------------------
// After cut-off, and at rest.

struct CoastCase {
  const char* name;
  double slope_rad;
  Integrator integrator;
};

class Coasting : public ::testing::TestWithParam<CoastCase> {};

TEST_P(Coasting, StopsInsideAStepAndThenStaysExactlyAtRest) {
  // With no torque the deceleration is mu g cos(phi) + g sin(phi) (eq. 16 with F_t = 0);
  // the stop is located inside its step, and static friction then holds the vehicle.
  const double slope = GetParam().slope_rad;
  const double v0 = top_speed(slope);
  const double h = 0.2;
  VehicleModel vehicle(paper_vehicle(GetParam().integrator, v0), paper_drivetrain());
  double stop_time = -1.0;
  for (int n = 0; n < 100 && stop_time < 0.0; ++n) {
    const VehicleStepOutputs out = vehicle.step(coasting_inputs(slope), h);
    if (out.stop_fraction >= 0.0) stop_time = (static_cast<double>(n) + out.stop_fraction) * h;
    ASSERT_GE(vehicle.velocity_mps(), 0.0) << "step " << n;
  }
  const double deceleration = kRolling * kGravity * std::cos(slope) + kGravity * std::sin(slope);
  EXPECT_NEAR(stop_time, v0 / deceleration, 1e-9);
  ASSERT_TRUE(vehicle.at_rest());

  const double rest_position = vehicle.position_m();
  for (int n = 0; n < 500; ++n) {
    const VehicleStepOutputs out = vehicle.step(coasting_inputs(slope), h);
    ASSERT_EQ(out.velocity_mps, 0.0) << "step " << n;
    ASSERT_EQ(out.forces.acceleration_mps2, 0.0) << "step " << n;
    ASSERT_LT(out.stop_fraction, 0.0);
  }
  EXPECT_EQ(vehicle.velocity_mps(), 0.0);
  EXPECT_EQ(vehicle.position_m(), rest_position);
}

INSTANTIATE_TEST_SUITE_P(
    FloorsAndIntegrators, Coasting,
    ::testing::Values(CoastCase{"FlatEuler", 0.0, Integrator::euler},
                      CoastCase{"UpslopeEuler", kSlopeRad, Integrator::euler},
                      CoastCase{"DownslopeEuler", -kSlopeRad, Integrator::euler},
                      CoastCase{"FlatRk4", 0.0, Integrator::rk4},
                      CoastCase{"UpslopeRk4", kSlopeRad, Integrator::rk4},
                      CoastCase{"DownslopeRk4", -kSlopeRad, Integrator::rk4}),
    [](const ::testing::TestParamInfo<CoastCase>& p) { return std::string(p.param.name); });

TEST(VehicleAtRest, OnASlopeWithoutTorqueStaticFrictionBalancesTheGradeForce) {
  // tan 3 deg < 0.136: the rolling resistance (eq. 7) as static friction holds eq. 9.
  ASSERT_LT(std::tan(kSlopeRad), kRolling);
  for (double slope : {kSlopeRad, -kSlopeRad}) {
    VehicleModel vehicle(paper_vehicle(), paper_drivetrain());
    const VehicleForces f = vehicle.forces(coasting_inputs(slope));
    EXPECT_EQ(f.rolling_resistance_n, -f.grade_resistance_n) << "slope " << slope;
    EXPECT_NE(f.grade_resistance_n, 0.0);
    EXPECT_EQ(f.acceleration_mps2, 0.0);
    EXPECT_EQ(f.inertia_force_n, 0.0);
    vehicle.step(coasting_inputs(slope), 0.2);
    EXPECT_EQ(vehicle.velocity_mps(), 0.0);
    EXPECT_EQ(vehicle.position_m(), 0.0);
  }
}

TEST(VehicleAtRest, WithTooLittleTorqueToBreakAwayStaysExactlyAtRest) {
  // Static friction (eq. 7 as the limit) balances F_t - F_g: a = 0 exactly, the vehicle
  // neither creeps nor rolls back, whatever the rounding of F_t - (F_t - F_g) - F_g.
  const DrivetrainConfig drivetrain = paper_drivetrain();
  int cases = 0;
  std::string moved;  // the cases that did not stay at rest
  for (double slope : {0.0, kSlopeRad, -kSlopeRad}) {
    // Breakaway where F_t - m g sin(phi) exceeds mu m g cos(phi): 0.98 N on the downslope.
    const double breakaway_n = kMassKg * kGravity * (kRolling * std::cos(slope) + std::sin(slope));
    for (int i = 1; 0.01 * i < breakaway_n; ++i, ++cases) {
      const double force_n = 0.01 * i;
      const VehicleInputs inputs{force_n * kWheelRadiusM / kGearRatio, 0.0, slope, kRolling};
      VehicleModel vehicle(paper_vehicle(), drivetrain);
      const VehicleStepOutputs out = vehicle.step(inputs, 0.2);
      ASSERT_NEAR(out.forces.tractive_force_n, force_n, 1e-12);
      if (out.forces.acceleration_mps2 != 0.0 || vehicle.velocity_mps() != 0.0) {
        moved += "\n  slope " + std::to_string(slope) + " rad, F_t " + std::to_string(force_n) +
                 " N: a = " + std::to_string(out.forces.acceleration_mps2 * 1e17) +
                 "e-17, v after the step = " + std::to_string(vehicle.velocity_mps() * 1e17) +
                 "e-17";
      }
    }
  }
  EXPECT_TRUE(moved.empty()) << "not held at rest in these of " << cases << " cases:" << moved;
}

TEST(VehicleAtRest, WithStallTorqueBreaksAwayForwards) {
  // At v = 0 eq. 16 gives a = F_max/m - mu g cos(phi) - g sin(phi) > 0 on every floor.
  for (Integrator integrator : {Integrator::euler, Integrator::rk4}) {
    for (double slope : {0.0, kSlopeRad, -kSlopeRad}) {
      VehicleModel vehicle(paper_vehicle(integrator), paper_drivetrain());
      const VehicleStepOutputs out = vehicle.step(powered_inputs(vehicle, slope), 0.2);
      EXPECT_NEAR(out.forces.rolling_resistance_n, kRolling * kMassKg * kGravity * std::cos(slope),
                  1e-12);
      EXPECT_NEAR(out.forces.acceleration_mps2, kForceSlope * top_speed(slope) / kMassKg, 1e-12);
      EXPECT_LT(out.stop_fraction, 0.0);
      EXPECT_GT(vehicle.velocity_mps(), 0.0);
      EXPECT_GE(vehicle.position_m(), 0.0);  // Euler: S_1 = S_0 + V_0 dt = 0 (eq. 20)
    }
  }
}

// ---------------------------------------------------------------------------------------
// Several motors (one per driven wheel): their tractive forces add up.

void expect_same_step(const VehicleStepOutputs& a, const VehicleStepOutputs& b,
                      const std::string& where) {
  EXPECT_EQ(a.position_m, b.position_m) << where;
  EXPECT_EQ(a.velocity_mps, b.velocity_mps) << where;
  EXPECT_EQ(a.forces.tractive_force_n, b.forces.tractive_force_n) << where;
  EXPECT_EQ(std::signbit(a.forces.tractive_force_n), std::signbit(b.forces.tractive_force_n))
      << where;
  EXPECT_EQ(a.forces.rolling_resistance_n, b.forces.rolling_resistance_n) << where;
  EXPECT_EQ(a.forces.grade_resistance_n, b.forces.grade_resistance_n) << where;
  EXPECT_EQ(a.forces.aero_drag_n, b.forces.aero_drag_n) << where;
  EXPECT_EQ(a.forces.inertia_force_n, b.forces.inertia_force_n) << where;
  EXPECT_EQ(a.forces.acceleration_mps2, b.forces.acceleration_mps2) << where;
  EXPECT_EQ(a.stop_fraction, b.stop_fraction) << where;
}

/// How a run hands the motors' torques to the vehicle.
enum class Drives { single_fields, set_drives_one, two_half_motors };

/// A full run of the paper's flat floor (Table 1, 200 ms steps, 10 s powered, then coasting
/// until at rest): the vehicle's step outputs, and its state after the last step.
std::vector<VehicleStepOutputs> flat_floor_run(Drives drives, Integrator integrator,
                                               VehicleModel::State* final_state) {
  const Scenario sc = paper_scenario("flat");
  EXPECT_EQ(terrain_of(sc).segments.size(), 1u);
  const FloorSegment floor = terrain_of(sc).segments.front();
  VehicleConfig vehicle_config = vehicle_of(sc);
  vehicle_config.integrator = integrator;
  VehicleModel vehicle(vehicle_config, vehicle_of(sc).drivetrain);
  const QuasiStaticMotor whole(first_motor(sc));
  MotorConfig half_config = first_motor(sc);  // each of two motors gives half the torque
  half_config.stall_torque_nm *= 0.5;
  half_config.torque_slope_nm_per_radps *= 0.5;
  const QuasiStaticMotor half_left(half_config), half_right(half_config);
  std::vector<VehicleStepOutputs> run;
  for (SimTimeNs t = 0; t <= sc.end.max_time_ns; t += vehicle_of(sc).period_ns) {
    const MotorInputs motor_in{shaft_speed_radps(vehicle_of(sc).drivetrain, vehicle.velocity_mps()),
                               sc.drive.voltage_at(t)};
    VehicleInputs in;
    in.slope_rad = floor.slope_rad;
    in.rolling_coefficient = floor.rolling_coefficient;
    if (drives == Drives::two_half_motors) {
      const MotorOutputs left = half_left.evaluate(motor_in);
      const MotorOutputs right = half_right.evaluate(motor_in);
      const MotorDrive both[] = {{left.shaft_torque_nm, left.torque_speed_slope_nm_per_radps},
                                 {right.shaft_torque_nm, right.torque_speed_slope_nm_per_radps}};
      EXPECT_TRUE(in.set_drives(both, 2));
    } else {
      const MotorOutputs m = whole.evaluate(motor_in);
      if (drives == Drives::set_drives_one) {
        const MotorDrive one{m.shaft_torque_nm, m.torque_speed_slope_nm_per_radps};
        EXPECT_TRUE(in.set_drives(&one, 1));
      } else {
        in = VehicleInputs{m.shaft_torque_nm, m.torque_speed_slope_nm_per_radps, floor.slope_rad,
                           floor.rolling_coefficient};
      }
    }
    const VehicleStepOutputs out = vehicle.step(in, to_seconds(vehicle_of(sc).period_ns));
    run.push_back(out);
    if (t >= sc.drive.cutoff_ns && out.velocity_mps == 0.0 && out.forces.acceleration_mps2 == 0.0)
      break;  // held at rest after cut-off: the run's end (end.stop_when_at_rest)
  }
  *final_state = VehicleModel::State(vehicle.position_m(), vehicle.velocity_mps());
  return run;
}

TEST(VehicleMultiMotor, TwoMotorsWithHalfTheTorqueEachFollowTheOneMotorTrajectory) {
  for (Integrator integrator : {Integrator::euler, Integrator::rk4}) {
    VehicleModel::State one_end, two_end;
    const auto one = flat_floor_run(Drives::single_fields, integrator, &one_end);
    const auto two = flat_floor_run(Drives::two_half_motors, integrator, &two_end);
    ASSERT_EQ(one.size(), two.size());
    ASSERT_GT(one.size(), 50u);   // 10 s powered at 200 ms, then the stop
    ASSERT_LT(one.size(), 300u);  // and it did stop before max_time
    EXPECT_GT(one_end(0), 9.0);   // Table 2: 9.57 m in all
    EXPECT_EQ(one_end(1), 0.0);
    for (std::size_t n = 0; n < one.size(); ++n) {
      const VehicleStepOutputs& a = one[n];
      const VehicleStepOutputs& b = two[n];
      EXPECT_NEAR(a.position_m, b.position_m, 1e-12) << "step " << n;
      EXPECT_NEAR(a.velocity_mps, b.velocity_mps, 1e-12) << "step " << n;
      EXPECT_NEAR(a.forces.tractive_force_n, b.forces.tractive_force_n, 1e-12) << "step " << n;
      EXPECT_NEAR(a.forces.rolling_resistance_n, b.forces.rolling_resistance_n, 1e-12);
      EXPECT_NEAR(a.forces.acceleration_mps2, b.forces.acceleration_mps2, 1e-12) << "step " << n;
      EXPECT_NEAR(a.stop_fraction, b.stop_fraction, 1e-12) << "step " << n;
    }
    EXPECT_NEAR(one_end(0), two_end(0), 1e-12);
    EXPECT_NEAR(one_end(1), two_end(1), 1e-12);
  }
}

TEST(VehicleMultiMotor, OneMotorThroughTheDrivesInterfaceIsBitIdenticalToTheSingleFields) {
  for (Integrator integrator : {Integrator::euler, Integrator::rk4}) {
    VehicleModel::State old_end, new_end;
    const auto old_way = flat_floor_run(Drives::single_fields, integrator, &old_end);
    const auto new_way = flat_floor_run(Drives::set_drives_one, integrator, &new_end);
    ASSERT_EQ(old_way.size(), new_way.size());
    for (std::size_t n = 0; n < old_way.size(); ++n)
      expect_same_step(old_way[n], new_way[n], "step " + std::to_string(n));
    EXPECT_EQ(old_end(0), new_end(0));
    EXPECT_EQ(old_end(1), new_end(1));
  }
  // A motor's -0.0 torque stays a -0.0 force: the sum starts from the first motor's force.
  const VehicleModel vehicle(paper_vehicle(Integrator::euler, 0.5), paper_drivetrain());
  VehicleInputs negative_zero = coasting_inputs(0.0);
  const MotorDrive drive{-0.0, 0.0};
  ASSERT_TRUE(negative_zero.set_drives(&drive, 1));
  EXPECT_TRUE(std::signbit(vehicle.forces(negative_zero).tractive_force_n));
  EXPECT_TRUE(std::signbit(vehicle.forces({-0.0, 0.0, 0.0, kRolling}).tractive_force_n));
}

TEST(VehicleMultiMotor, SumsTheTractiveForcesAndForceSlopesOfUpToEightMotors) {
  const DrivetrainConfig drivetrain = paper_drivetrain();
  const double torques[] = {0.001, 0.0007, -0.0002, 0.0011, 0.0003, 0.0009, 0.0004, 0.0006};
  const double slopes[] = {-1e-6, -2e-6, -3e-6, -1.5e-6, -0.5e-6, -2.5e-6, -1e-6, -4e-6};
  MotorDrive drives[VehicleInputs::kMaxMotorDrives];
  double torque_sum = 0.0, slope_sum = 0.0;
  for (std::size_t i = 0; i < VehicleInputs::kMaxMotorDrives; ++i) {
    drives[i] = {torques[i], slopes[i]};
    torque_sum += torques[i];
    slope_sum += slopes[i];
  }
  VehicleInputs eight = coasting_inputs(kSlopeRad);
  ASSERT_TRUE(eight.set_drives(drives, VehicleInputs::kMaxMotorDrives));
  EXPECT_EQ(eight.extra_drive_count, VehicleInputs::kMaxMotorDrives - 1);
  EXPECT_FALSE(eight.add_drive({1.0, 0.0}));  // full
  const VehicleInputs too_many_before = eight;
  MotorDrive nine[VehicleInputs::kMaxMotorDrives + 1] = {};
  EXPECT_FALSE(eight.set_drives(nine, VehicleInputs::kMaxMotorDrives + 1));
  EXPECT_EQ(eight.shaft_torque_nm, too_many_before.shaft_torque_nm);  // unchanged
  EXPECT_EQ(eight.extra_drive_count, too_many_before.extra_drive_count);

  // The same as one motor giving the summed torque and slope (eq. 3 is linear in T).
  const VehicleInputs one{torque_sum, slope_sum, kSlopeRad, kRolling};
  for (Integrator integrator : {Integrator::euler, Integrator::rk4}) {
    VehicleModel a(paper_vehicle(integrator, 0.6), drivetrain);
    VehicleModel b(paper_vehicle(integrator, 0.6), drivetrain);
    EXPECT_NEAR(a.forces(eight).tractive_force_n, tractive_force_n(drivetrain, torque_sum), 1e-12);
    for (int n = 0; n < 20; ++n) {
      const VehicleStepOutputs x = a.step(eight, 0.2);
      const VehicleStepOutputs y = b.step(one, 0.2);
      EXPECT_NEAR(x.forces.acceleration_mps2, y.forces.acceleration_mps2, 1e-12) << n;
    }
    EXPECT_NEAR(a.velocity_mps(), b.velocity_mps(), 1e-12);
    EXPECT_NEAR(a.position_m(), b.position_m(), 1e-12);
    EXPECT_GT(a.position_m(), 0.6 * 0.2);  // it moved, and the slope term mattered in RK4
  }

  // add_drive puts a further motor beside the single fields; a count beyond the capacity
  // counts as the capacity.
  VehicleInputs two = coasting_inputs(0.0);
  two.shaft_torque_nm = 0.001;
  ASSERT_TRUE(two.add_drive({0.002, 0.0}));
  const VehicleModel vehicle(paper_vehicle(Integrator::euler, 0.5), drivetrain);
  EXPECT_NEAR(vehicle.forces(two).tractive_force_n, tractive_force_n(drivetrain, 0.003), 1e-15);
  VehicleInputs overfull = eight;
  overfull.extra_drive_count = 1000;
  EXPECT_EQ(vehicle.forces(overfull).tractive_force_n, vehicle.forces(eight).tractive_force_n);
}

}  // namespace
}  // namespace cosim
