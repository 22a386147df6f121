#pragma once
// PMDC motor models. Plain C++: no DDS, no wall clock.
//
// Quasi-static (paper eq. 4): the torque follows the present shaft speed at once,
//   T_shaft = (V / V_rated) * T_stall - K * omega      while the supply is on,
//   T_shaft = 0                                        after cut-off (open circuit).
// Dynamic: the armature circuit  L di/dt = V - R i - k_e omega,  T_shaft = k_t i.
//   Its steady state (di/dt = 0) is T = k_t V / R - (k_t k_e / R) omega, the quasi-static
//   line with T_stall = k_t V / R and K = k_t k_e / R.
#include <memory>

#include "motor/motor_config.hpp"

namespace cosim {

struct MotorInputs {
  double shaft_speed_radps = 0.0;  ///< omega
  double voltage_v = 0.0;          ///< supply voltage; 0 means cut off (open circuit)
};

struct MotorOutputs {
  double shaft_torque_nm = 0.0;
  double shaft_speed_radps = 0.0;
  double current_a = 0.0;
  double voltage_v = 0.0;
  double torque_speed_slope_nm_per_radps = 0.0;  ///< dT/domega holding for this step
};

/// Life cycle: construct from a validated config, then call step() once per motor step
/// with that step's inputs. step() returns the outputs at the step's instant and advances
/// any internal state to the next step.
class MotorModel {
 public:
  virtual ~MotorModel() = default;
  virtual MotorOutputs step(const MotorInputs& inputs, double step_s) = 0;
  /// True when the output at a step depends on that step's inputs (an ordering constraint).
  virtual bool direct_feedthrough() const = 0;
};

class QuasiStaticMotor final : public MotorModel {
 public:
  explicit QuasiStaticMotor(const MotorConfig& config);
  /// Eq. 4, evaluated for the given inputs.
  MotorOutputs evaluate(const MotorInputs& inputs) const;
  MotorOutputs step(const MotorInputs& inputs, double step_s) override;
  bool direct_feedthrough() const override { return true; }

 private:
  double stall_torque_nm_;
  double torque_slope_nm_per_radps_;
  double rated_voltage_v_;
  double torque_constant_nm_per_a_;
};

class DynamicMotor final : public MotorModel {
 public:
  explicit DynamicMotor(const MotorConfig& config);
  /// Torque k_t * i from the present current; the current then advances over step_s with
  /// omega and V held (exact solution of the linear circuit, stable for any step).
  MotorOutputs step(const MotorInputs& inputs, double step_s) override;
  bool direct_feedthrough() const override { return false; }
  double current_a() const { return current_a_; }

 private:
  double resistance_ohm_;
  double inductance_h_;
  double torque_constant_nm_per_a_;
  double back_emf_constant_v_per_radps_;
  double current_a_ = 0.0;
};

std::unique_ptr<MotorModel> make_motor(const MotorConfig& config);

/// omega = G * v / r (eq. 5): shaft speed for a vehicle speed.
double shaft_speed_radps(const DrivetrainConfig& drivetrain, double velocity_mps);
/// F_t = eta * G * T / r (eq. 3): tractive force for a shaft torque.
double tractive_force_n(const DrivetrainConfig& drivetrain, double shaft_torque_nm);

}  // namespace cosim
