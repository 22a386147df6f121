#pragma once
// Longitudinal vehicle dynamics (paper section 3-4). Plain C++: no DDS, no wall clock.
//
// Forces, positive against the direction of travel except F_t:
//   F_t  = eta G T / r                      tractive force          (eq. 3)
//   F_r  = mu_r m g cos(phi) sign(v)         rolling resistance      (eq. 7)
//   F_ad = 1/2 rho A_f C_d v |v|             aerodynamic drag        (eq. 8)
//   F_g  = m g sin(phi)                      grade, phi > 0 uphill   (eq. 9)
//   a    = (F_t - F_r - F_ad - F_g) / m                              (eq. 14, 16, 22, 23)
//   F_a  = m a                               inertia force           (eq. 10, 21)
// At rest, rolling resistance is static friction: it balances the other forces up to
// mu_r m g cos(phi) and so never pushes the vehicle backwards.
//
// Within a step the floor is held; the tractive force is F_t,k plus its slope against
// speed (from the motor's dT/domega) times (v - v_k), so Euler gives eq. 19-20 exactly and
// RK4 is exact for the paper's linear motor. A step in which the speed would change sign
// ends at rest: the stop is located inside the step (Euler: at v_k / -a_k).
//
// Several motors (e.g. one per driven wheel) each drive through the same drivetrain; their
// tractive forces and force slopes add up: F_t = sum_i eta G T_i / r.
#include <Eigen/Core>
#include <array>
#include <cstddef>

#include "motor/motor_config.hpp"
#include "vehicle/vehicle_config.hpp"

namespace cosim {

/// One motor's shaft torque and its dT/domega, as the motor reports them.
struct MotorDrive {
  double shaft_torque_nm = 0.0;
  double torque_speed_slope_nm_per_radps = 0.0;
};

struct VehicleInputs {
  /// Most motors one vehicle takes: the first plus kMaxMotorDrives - 1 extra drives.
  static constexpr std::size_t kMaxMotorDrives = 8;

  double shaft_torque_nm = 0.0;                  ///< the first (or only) motor
  double torque_speed_slope_nm_per_radps = 0.0;  ///< the first (or only) motor
  double slope_rad = 0.0;
  double rolling_coefficient = 0.0;
  /// Further motors, extra_drives[0, extra_drive_count); their tractive forces are added to
  /// the first motor's. Fixed capacity: no allocation. A count above the capacity is
  /// taken as the capacity.
  std::array<MotorDrive, kMaxMotorDrives - 1> extra_drives{};
  std::size_t extra_drive_count = 0;

  /// Sets all motors at once: drives[0] becomes the first motor (shaft_torque_nm,
  /// torque_speed_slope_nm_per_radps), the others the extra drives; count 0 means no
  /// torque. Returns false, changing nothing, when count exceeds kMaxMotorDrives.
  bool set_drives(const MotorDrive* drives, std::size_t count);
  /// Adds one further motor; returns false, changing nothing, when full.
  bool add_drive(const MotorDrive& drive);
};

struct VehicleForces {
  double tractive_force_n = 0.0;
  double rolling_resistance_n = 0.0;
  double grade_resistance_n = 0.0;
  double aero_drag_n = 0.0;
  double inertia_force_n = 0.0;
  double acceleration_mps2 = 0.0;
};

/// The state at a step and the forces acting at that instant.
struct VehicleStepOutputs {
  double position_m = 0.0;
  double velocity_mps = 0.0;
  VehicleForces forces;
  /// Fraction of the step after which the vehicle came to rest, or a negative value.
  double stop_fraction = -1.0;
};

/// Life cycle: construct from validated configs; each step, read position()/velocity()
/// (what the motor and terrain need), then call step() with the inputs for that step.
class VehicleModel {
 public:
  using State = Eigen::Vector2d;  ///< (position_m, velocity_mps)

  VehicleModel(const VehicleConfig& vehicle, const DrivetrainConfig& drivetrain);

  double position_m() const { return state_(0); }
  double velocity_mps() const { return state_(1); }
  bool at_rest() const { return state_(1) == 0.0; }

  /// Forces at the present state for the given inputs (eq. 3, 7-10, 14).
  VehicleForces forces(const VehicleInputs& inputs) const;
  /// Outputs at the present state, then advances the state by one step of step_s.
  VehicleStepOutputs step(const VehicleInputs& inputs, double step_s);

 private:
  State advance(const State& from, double h, const VehicleInputs& inputs, double friction_n,
                double tractive_n) const;
  double drag_n(double velocity_mps) const;
  /// Sum of the motors' tractive forces (eq. 3), starting from the first motor's.
  double total_tractive_force_n(const VehicleInputs& inputs) const;
  /// Sum of the motors' dF_t/dv, starting from the first motor's.
  double total_tractive_slope_n_per_mps(const VehicleInputs& inputs) const;

  VehicleConfig config_;
  DrivetrainConfig drivetrain_;
  State state_;
};

}  // namespace cosim
