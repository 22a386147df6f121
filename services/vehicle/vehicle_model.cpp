#include "vehicle/vehicle_model.hpp"

#include <cmath>

#include "cosim/integrators.hpp"
#include "motor/motor_model.hpp"

namespace cosim {
namespace {

double sign(double x) { return x > 0.0 ? 1.0 : (x < 0.0 ? -1.0 : 0.0); }

std::size_t extra_drives_of(const VehicleInputs& inputs) {
  return inputs.extra_drive_count < inputs.extra_drives.size() ? inputs.extra_drive_count
                                                               : inputs.extra_drives.size();
}

}  // namespace

bool VehicleInputs::set_drives(const MotorDrive* drives, std::size_t count) {
  if (count > kMaxMotorDrives) return false;
  const MotorDrive first = count > 0 ? drives[0] : MotorDrive{};
  shaft_torque_nm = first.shaft_torque_nm;
  torque_speed_slope_nm_per_radps = first.torque_speed_slope_nm_per_radps;
  extra_drive_count = count > 0 ? count - 1 : 0;
  for (std::size_t i = 0; i < extra_drive_count; ++i) extra_drives[i] = drives[i + 1];
  return true;
}

bool VehicleInputs::add_drive(const MotorDrive& drive) {
  if (extra_drive_count >= extra_drives.size()) return false;
  extra_drives[extra_drive_count++] = drive;
  return true;
}

VehicleModel::VehicleModel(const VehicleConfig& vehicle, const DrivetrainConfig& drivetrain)
    : config_(vehicle),
      drivetrain_(drivetrain),
      state_(vehicle.initial_position_m, vehicle.initial_velocity_mps) {}

double VehicleModel::drag_n(double velocity_mps) const {
  // Eq. 8, signed so that drag always opposes the motion.
  return 0.5 * config_.air_density_kgpm3 * config_.frontal_area_m2 * config_.drag_coefficient *
         velocity_mps * std::abs(velocity_mps);
}

double VehicleModel::total_tractive_force_n(const VehicleInputs& inputs) const {
  // The first motor's force exactly as for a single motor (no 0.0 + F, which would turn a
  // -0.0 into +0.0), then the others added to it.
  double sum = tractive_force_n(drivetrain_, inputs.shaft_torque_nm);
  const std::size_t extra = extra_drives_of(inputs);
  for (std::size_t i = 0; i < extra; ++i)
    sum += tractive_force_n(drivetrain_, inputs.extra_drives[i].shaft_torque_nm);
  return sum;
}

double VehicleModel::total_tractive_slope_n_per_mps(const VehicleInputs& inputs) const {
  // dF_t/dv = eta G^2 / r^2 * dT/domega: the motor's line, continued inside the step.
  double sum = tractive_force_n(
      drivetrain_, shaft_speed_radps(drivetrain_, 1.0) * inputs.torque_speed_slope_nm_per_radps);
  const std::size_t extra = extra_drives_of(inputs);
  for (std::size_t i = 0; i < extra; ++i) {
    sum +=
        tractive_force_n(drivetrain_, shaft_speed_radps(drivetrain_, 1.0) *
                                          inputs.extra_drives[i].torque_speed_slope_nm_per_radps);
  }
  return sum;
}

VehicleForces VehicleModel::forces(const VehicleInputs& inputs) const {
  const double m = config_.mass_kg;
  const double g = config_.gravity_mps2;
  const double v = velocity_mps();
  VehicleForces f;
  f.tractive_force_n = total_tractive_force_n(inputs);        // eq. 3
  f.grade_resistance_n = m * g * std::sin(inputs.slope_rad);  // eq. 9
  f.aero_drag_n = drag_n(v);                                  // eq. 8
  const double rolling_max_n =
      inputs.rolling_coefficient * m * g * std::cos(inputs.slope_rad);  // eq. 7
  const double driving_n = f.tractive_force_n - f.grade_resistance_n;
  const bool held = v == 0.0 && std::abs(driving_n) <= rolling_max_n;
  if (v != 0.0) {
    f.rolling_resistance_n = rolling_max_n * sign(v);
  } else {
    // At rest: static friction holds the vehicle unless the other forces exceed it.
    f.rolling_resistance_n = held ? driving_n : rolling_max_n * sign(driving_n);
  }
  // Eq. 14 (eq. 16 with the motor line; eq. 22 flat, eq. 23 downslope). Held at rest the
  // acceleration is exactly zero: F_t - (F_t - F_g) - F_g may round to +-1e-17.
  f.acceleration_mps2 =
      held ? 0.0
           : (f.tractive_force_n - f.rolling_resistance_n - f.aero_drag_n - f.grade_resistance_n) /
                 m;
  f.inertia_force_n = m * f.acceleration_mps2;  // eq. 21
  return f;
}

VehicleModel::State VehicleModel::advance(const State& from, double h, const VehicleInputs& inputs,
                                          double friction_n, double tractive_n) const {
  const double m = config_.mass_kg;
  const double v0 = from(1);
  // dF_t/dv = eta G^2 / r^2 * dT/domega: the motors' lines, continued inside the step.
  const double tractive_slope = total_tractive_slope_n_per_mps(inputs);
  const double grade_n = m * config_.gravity_mps2 * std::sin(inputs.slope_rad);
  auto derivative = [&](const State& x) {
    const double v = x(1);
    const double traction = tractive_n + tractive_slope * (v - v0);
    return State(v, (traction - friction_n - drag_n(v) - grade_n) / m);
  };
  if (config_.integrator == Integrator::rk4) return rk4_step(from, h, derivative);
  return euler_step(from, h, derivative);
}

VehicleStepOutputs VehicleModel::step(const VehicleInputs& inputs, double step_s) {
  VehicleStepOutputs out;
  out.position_m = position_m();
  out.velocity_mps = velocity_mps();
  out.forces = forces(inputs);
  const double v0 = velocity_mps();
  if (v0 == 0.0 && out.forces.acceleration_mps2 == 0.0) return out;  // held at rest

  State next =
      advance(state_, step_s, inputs, out.forces.rolling_resistance_n, out.forces.tractive_force_n);
  // The direction the vehicle moves in during this step (at rest: where it breaks away to).
  const double direction = v0 != 0.0 ? sign(v0) : sign(out.forces.acceleration_mps2);
  if (sign(next(1)) == -direction) {
    // The speed reaches zero inside the step: stop there. Euler's speed is linear in time,
    // so the instant is exact; RK4's is found by bisection on the step length.
    double fraction = 0.0;
    if (config_.integrator == Integrator::euler) {
      fraction = v0 / (-out.forces.acceleration_mps2 * step_s);
    } else {
      double lo = 0.0, hi = 1.0;
      for (int i = 0; i < 60; ++i) {
        const double mid = 0.5 * (lo + hi);
        const State probe = advance(state_, mid * step_s, inputs, out.forces.rolling_resistance_n,
                                    out.forces.tractive_force_n);
        (sign(probe(1)) == -direction ? hi : lo) = mid;
      }
      fraction = 0.5 * (lo + hi);
    }
    next = advance(state_, fraction * step_s, inputs, out.forces.rolling_resistance_n,
                   out.forces.tractive_force_n);
    next(1) = 0.0;
    out.stop_fraction = fraction;
  }
  state_ = next;
  return out;
}

}  // namespace cosim
