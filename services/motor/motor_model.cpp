#include "motor/motor_model.hpp"

#include <cmath>

namespace cosim {

QuasiStaticMotor::QuasiStaticMotor(const MotorConfig& config)
    : stall_torque_nm_(config.stall_torque_nm),
      torque_slope_nm_per_radps_(config.torque_slope_nm_per_radps),
      rated_voltage_v_(config.rated_voltage_v),
      // k_t of the equivalent armature (see DynamicMotor): K * V / T_stall, for the current.
      torque_constant_nm_per_a_(config.torque_constant_nm_per_a > 0.0
                                    ? config.torque_constant_nm_per_a
                                    : config.torque_slope_nm_per_radps * config.rated_voltage_v /
                                          config.stall_torque_nm) {}

MotorOutputs QuasiStaticMotor::evaluate(const MotorInputs& inputs) const {
  MotorOutputs out;
  out.shaft_speed_radps = inputs.shaft_speed_radps;
  // PWM stage: at duty 1, 1.0 * V is exactly V, so the paper's results are unchanged.
  const double duty = clamp_duty(inputs.duty);
  const double voltage_v = duty * inputs.voltage_v;
  out.voltage_v = voltage_v;
  if (voltage_v <= 0.0) return out;  // cut off: open circuit, no current, no torque
  // Eq. 4: T = T_max - K * omega, T_max scaled with the (applied) voltage.
  out.shaft_torque_nm = stall_torque_nm_ * (voltage_v / rated_voltage_v_) -
                        torque_slope_nm_per_radps_ * inputs.shaft_speed_radps;
  out.torque_speed_slope_nm_per_radps = -torque_slope_nm_per_radps_;
  out.current_a =
      torque_constant_nm_per_a_ > 0.0 ? out.shaft_torque_nm / torque_constant_nm_per_a_ : 0.0;
  out.supply_current_a = duty * out.current_a;
  return out;
}

MotorOutputs QuasiStaticMotor::step(const MotorInputs& inputs, double /*step_s*/) {
  return evaluate(inputs);
}

DynamicMotor::DynamicMotor(const MotorConfig& config)
    : resistance_ohm_(config.armature_resistance_ohm),
      inductance_h_(config.armature_inductance_h),
      torque_constant_nm_per_a_(config.torque_constant_nm_per_a),
      back_emf_constant_v_per_radps_(config.back_emf_constant_v_per_radps) {}

MotorOutputs DynamicMotor::step(const MotorInputs& inputs, double step_s) {
  MotorOutputs out;
  out.shaft_speed_radps = inputs.shaft_speed_radps;
  // PWM stage: at duty 1, 1.0 * V is exactly V, so the results are unchanged.
  const double duty = clamp_duty(inputs.duty);
  const double voltage_v = duty * inputs.voltage_v;
  out.voltage_v = voltage_v;
  // Cut off: the circuit opens (the flyback transient is not modelled); at once when the
  // schedule said so ahead, else after this step's outputs (the current is state).
  const bool open = voltage_v <= 0.0;
  if (open && inputs.supply_known_ahead) {
    current_a_ = 0.0;
    return out;
  }
  out.current_a = current_a_;
  out.shaft_torque_nm = torque_constant_nm_per_a_ * current_a_;
  out.supply_current_a = duty * current_a_;
  if (open) {
    current_a_ = 0.0;
    return out;
  }
  // L di/dt = V - R i - k_e omega with V, omega held: i relaxes exponentially to i_ss.
  const double steady_current_a =
      (voltage_v - back_emf_constant_v_per_radps_ * inputs.shaft_speed_radps) / resistance_ohm_;
  const double decay = std::exp(-resistance_ohm_ * step_s / inductance_h_);
  current_a_ = steady_current_a + (current_a_ - steady_current_a) * decay;
  return out;
}

double DynamicMotor::supply_current_a(const MotorInputs& inputs) const {
  const double duty = clamp_duty(inputs.duty);
  if (inputs.supply_known_ahead && duty * inputs.voltage_v <= 0.0) return 0.0;
  return duty * current_a_;
}

std::unique_ptr<MotorModel> make_motor(const MotorConfig& config) {
  if (config.model == MotorModelKind::dynamic) return std::make_unique<DynamicMotor>(config);
  return std::make_unique<QuasiStaticMotor>(config);
}

double clamp_duty(double duty) {
  if (duty >= 1.0) return 1.0;
  return duty > 0.0 ? duty : 0.0;  // also NaN (every comparison false) -> 0, off
}

double shaft_speed_radps(const DrivetrainConfig& drivetrain, double velocity_mps) {
  return drivetrain.gear_ratio * velocity_mps / drivetrain.wheel_radius_m;
}

double tractive_force_n(const DrivetrainConfig& drivetrain, double shaft_torque_nm) {
  return drivetrain.efficiency * drivetrain.gear_ratio * shaft_torque_nm /
         drivetrain.wheel_radius_m;
}

}  // namespace cosim
