#pragma once
// PMDC motor models. Plain C++: no DDS, no wall clock.
//
// Quasi-static (paper eq. 4): the torque follows the present shaft speed at once,
//   T_shaft = (V / V_rated) * T_stall - K * omega      while the supply is on,
//   T_shaft = 0                                        after cut-off (open circuit).
// Dynamic: the armature circuit  L di/dt = V - R i - k_e omega,  T_shaft = k_t i.
//   Its steady state (di/dt = 0) is T = k_t V / R - (k_t k_e / R) omega, the quasi-static
//   line with T_stall = k_t V / R and K = k_t k_e / R.
//
// Both are fed through an ideal (lossless, averaged) PWM stage between the supply (a
// battery connection) and the armature: with duty cycle d in [0, 1],
//   V = d * V_supply              voltage applied to the armature (V above),
//   I_supply = d * i              current drawn from the supply,
// so that V_supply * I_supply = V * i. At V <= 0 (supply cut off, or d = 0) the armature
// circuit is open: no current, no torque.
#include <memory>

#include "motor/motor_config.hpp"

namespace cosim {

struct MotorInputs {
  double shaft_speed_radps = 0.0;  ///< omega
  /// Supply voltage V_supply (the battery connection, before the PWM stage); 0 means cut
  /// off (open circuit).
  double voltage_v = 0.0;
  /// PWM duty cycle d (from a speed controller): the armature sees d * voltage_v. Clamped
  /// into [0, 1] by the model (NaN counts as 0, off); the host validates inputs. The
  /// default 1 passes the supply voltage through unchanged (bit for bit).
  double duty = 1.0;
  /// Whether voltage_v is known before the step's other outputs are needed (the drive
  /// schedule, a parameter) rather than read from a connection (a battery). Only the
  /// dynamic motor's cut-off depends on it: with a scheduled supply the circuit opens at
  /// the cut-off step itself (the paper's drive); with a connected supply the armature
  /// current stays state, so the circuit opens from the next step and the current the
  /// supply delivers at a step never depends on that step's supply voltage.
  bool supply_known_ahead = true;
};

struct MotorOutputs {
  double shaft_torque_nm = 0.0;
  double shaft_speed_radps = 0.0;
  double current_a = 0.0;  ///< armature current i
  /// Voltage applied to the armature: d * V_supply (at d = 1 exactly the supply voltage).
  double voltage_v = 0.0;
  double torque_speed_slope_nm_per_radps = 0.0;  ///< dT/domega holding for this step
  /// Current drawn from the supply: d * current_a (at d = 1 exactly current_a).
  double supply_current_a = 0.0;
};

/// Life cycle: construct from a validated config, then call step() once per motor step
/// with that step's inputs. step() returns the outputs at the step's instant and advances
/// any internal state to the next step.
class MotorModel {
 public:
  virtual ~MotorModel() = default;
  virtual MotorOutputs step(const MotorInputs& inputs, double step_s) = 0;
  /// True when the output at a step depends on that step's inputs (an ordering constraint).
  /// Per output, for the inputs of the same step (speed omega, supply voltage V_s, duty d):
  ///   QuasiStaticMotor (true): shaft_speed <- omega; voltage <- V_s, d; torque, current
  ///     and supply_current <- omega, V_s, d; torque_speed_slope <- V_s, d (on/off only).
  ///   DynamicMotor (false): shaft_speed <- omega; voltage <- V_s, d; supply_current <- d
  ///     (times the present current, which is state); torque, current and
  ///     torque_speed_slope (always 0) <- none; omega, V_s and d only move the next state.
  ///     At cut-off (d * V_s <= 0) with a scheduled supply (supply_known_ahead) the circuit
  ///     opens at once: torque, current and supply_current are 0 at that very step. With a
  ///     connected supply it opens from the next step: the outputs at the cut-off step
  ///     still follow the present current, so supply_current never depends on V_s.
  virtual bool direct_feedthrough() const = 0;
  /// The current step() would report as drawn from the supply, from the inputs its
  /// supply_current_a depends on (see direct_feedthrough); the state is left as it is.
  virtual double supply_current_a(const MotorInputs& inputs) const = 0;
};

class QuasiStaticMotor final : public MotorModel {
 public:
  explicit QuasiStaticMotor(const MotorConfig& config);
  /// Eq. 4, evaluated for the given inputs with V = duty * supply voltage; the current
  /// follows the applied voltage at once (T / k_t), the supply current is duty * that.
  MotorOutputs evaluate(const MotorInputs& inputs) const;
  MotorOutputs step(const MotorInputs& inputs, double step_s) override;
  bool direct_feedthrough() const override { return true; }
  double supply_current_a(const MotorInputs& inputs) const override {
    return evaluate(inputs).supply_current_a;
  }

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
  /// omega and V = duty * supply voltage held (exact solution of the linear circuit, stable
  /// for any step). The supply current is duty * the present current.
  MotorOutputs step(const MotorInputs& inputs, double step_s) override;
  bool direct_feedthrough() const override { return false; }
  /// duty x the present current; with a scheduled supply, 0 at a cut-off step.
  double supply_current_a(const MotorInputs& inputs) const override;
  double current_a() const { return current_a_; }

 private:
  double resistance_ohm_;
  double inductance_h_;
  double torque_constant_nm_per_a_;
  double back_emf_constant_v_per_radps_;
  double current_a_ = 0.0;
};

std::unique_ptr<MotorModel> make_motor(const MotorConfig& config);

/// The duty cycle the PWM stage applies: duty clamped into [0, 1], NaN as 0 (off).
double clamp_duty(double duty);

/// omega = G * v / r (eq. 5): shaft speed for a vehicle speed.
double shaft_speed_radps(const DrivetrainConfig& drivetrain, double velocity_mps);
/// F_t = eta * G * T / r (eq. 3): tractive force for a shaft torque.
double tractive_force_n(const DrivetrainConfig& drivetrain, double shaft_torque_nm);

}  // namespace cosim
