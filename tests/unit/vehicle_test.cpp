// Longitudinal vehicle dynamics: the forces (eq. 7-10), the acceleration (eq. 16, 22, 23),
// the Euler scheme (eq. 19-20) and RK4 against the closed-form solution, the stop after
// cut-off and static friction at rest.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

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

}  // namespace
}  // namespace cosim
