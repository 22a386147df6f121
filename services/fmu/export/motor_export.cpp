// The motor kind's quasi-static PMDC motor (paper eq. 4, QuasiStaticMotor) as an FMU.
//
// The builtin motor's supply voltage is the drive schedule (`drive:`: supply_voltage_v
// from power_on_s until cutoff_s, else 0) unless its input supply_voltage_v is connected
// (a battery), and its rated voltage is always the drive's supply_voltage_v. An FMU cannot
// tell whether its input is connected, so the parameter supply_voltage_connected says it:
// false (the default, the paper's wiring) takes the voltage from the drive_* parameters at
// the communication point (whole nanoseconds, compared as the builtin motor compares them)
// and ignores the input; true takes the input, as the builtin motor does when it is
// connected. The torque line is given in the wheel form (Table 1) unless stall_torque_nm
// is > 0, which selects the shaft form; the conversion is the kind's (motor_kind.cpp).
//
// Every output is what the builtin motor publishes on motor_state at the same step (plus
// supply_current_a, which it publishes on <motor>_supply when that is read): row n of the
// FMU (its outputs at t_n, after the inputs of step n are set) is row n of motor_state.
// The quasi-static motor has no state: advancing does nothing.
#include <memory>
#include <stdexcept>

#include "cosim/components.hpp"
#include "fmu/export/exported_model.hpp"
#include "motor/motor_config.hpp"
#include "motor/motor_model.hpp"

namespace cosim::fmu_export {
namespace {

enum Ref : unsigned {
  kMaxTractiveForce,
  kWheelTorqueSlope,
  kStallTorque,
  kTorqueSlope,
  kGearRatio,
  kEfficiency,
  kWheelRadius,
  kPowerOn,
  kCutoff,
  kSupplyVoltage,
  kSupplyConnected,
  // inputs
  kShaftSpeedIn,
  kSupplyVoltageIn,
  kDuty,
  // outputs
  kShaftTorque,
  kShaftSpeed,
  kCurrent,
  kVoltage,
  kTorqueSpeedSlope,
  kSupplyCurrent,
};

class MotorExport final : public ExportedModel {
 public:
  MotorExport(const MotorConfig& config, const DriveSchedule& drive, bool supply_connected)
      : motor_(config), drive_(drive), supply_connected_(supply_connected) {}

  void outputs(Values& v, double time_s) const override {
    // As MotorParticipant::inputs_of: the schedule at the step's instant, or the input.
    MotorInputs in;
    in.shaft_speed_radps = v[kShaftSpeedIn];
    in.voltage_v =
        supply_connected_ ? v[kSupplyVoltageIn] : drive_.voltage_at(to_nanoseconds(time_s));
    in.duty = v[kDuty];
    in.supply_known_ahead = !supply_connected_;
    const MotorOutputs o = motor_.evaluate(in);
    v[kShaftTorque] = o.shaft_torque_nm;
    v[kShaftSpeed] = o.shaft_speed_radps;
    v[kCurrent] = o.current_a;
    v[kVoltage] = o.voltage_v;
    v[kTorqueSpeedSlope] = o.torque_speed_slope_nm_per_radps;
    v[kSupplyCurrent] = o.supply_current_a;
  }
  void advance(const Values&, double, double) override {}  // no state (eq. 4)

 private:
  QuasiStaticMotor motor_;
  DriveSchedule drive_;
  bool supply_connected_;
};

std::unique_ptr<ExportedModel> make_motor(const Values& v) {
  DrivetrainConfig d;
  d.gear_ratio = v[kGearRatio];
  d.efficiency = v[kEfficiency];
  d.wheel_radius_m = v[kWheelRadius];
  DriveSchedule drive;
  drive.power_on_ns = to_nanoseconds(v[kPowerOn]);
  drive.cutoff_ns = to_nanoseconds(v[kCutoff]);
  drive.supply_voltage_v = v[kSupplyVoltage];
  if (drive.cutoff_ns < drive.power_on_ns)
    throw std::invalid_argument("drive_cutoff_s: must not be before drive_power_on_s");
  MotorConfig m;
  m.rated_voltage_v = drive.supply_voltage_v;  // as configure_motor: the drive's voltage
  if (v[kStallTorque] > 0.0) {                 // the shaft form
    m.stall_torque_nm = v[kStallTorque];
    m.torque_slope_nm_per_radps = v[kTorqueSlope];
  } else {  // the wheel form, converted as the kind's read_line converts it
    if (!(v[kMaxTractiveForce] > 0.0))
      throw std::invalid_argument(
          "max_tractive_force_n: must be > 0 (or give the shaft form: stall_torque_nm > 0)");
    const double reduction = d.efficiency * d.gear_ratio;  // eta * G
    m.stall_torque_nm = v[kMaxTractiveForce] * d.wheel_radius_m / reduction;
    m.torque_slope_nm_per_radps =
        v[kWheelTorqueSlope] * d.wheel_radius_m / (reduction * d.gear_ratio);
  }
  return std::make_unique<MotorExport>(m, drive, v[kSupplyConnected] != 0.0);
}

Definition motor() {
  const DrivetrainConfig d;
  const DriveSchedule drive;
  const NumberRange positive = NumberRange::positive(), non_negative = NumberRange::non_negative();
  Definition def;
  def.model_identifier = "cosim_motor";
  def.kind = "motor";
  def.note =
      "Quasi-static model (T = T_stall - K omega). Supply voltage: the drive schedule "
      "(drive_* parameters) unless supply_voltage_connected, then the input supply_voltage_v.";
  def.variables = {
      real_parameter(kMaxTractiveForce, "max_tractive_force_n", 2.8, "N",
                     "wheel form: F_t at stall (Table 1)", non_negative),
      real_parameter(kWheelTorqueSlope, "wheel_torque_slope_nm_per_mps", 0.0284, "N.s",
                     "wheel form: K_m of eq. 6 (Table 1)", non_negative),
      real_parameter(kStallTorque, "stall_torque_nm", 0.0, "N.m",
                     "shaft form: T_stall at the rated voltage; 0 takes the wheel form",
                     non_negative),
      real_parameter(kTorqueSlope, "torque_slope_nm_per_radps", 0.0, "N.m.s/rad",
                     "shaft form: K (used when stall_torque_nm > 0)", non_negative),
      real_parameter(kGearRatio, "gear_ratio", d.gear_ratio, "1", "drivetrain: G", positive),
      real_parameter(kEfficiency, "efficiency", d.efficiency, "1", "drivetrain: eta",
                     NumberRange::left_open(0.0, 1.0)),
      real_parameter(kWheelRadius, "wheel_radius_m", d.wheel_radius_m, "m", "drivetrain: r",
                     positive),
      real_parameter(kPowerOn, "drive_power_on_s", to_seconds(drive.power_on_ns), "s",
                     "drive: supply switched on", non_negative),
      real_parameter(kCutoff, "drive_cutoff_s", to_seconds(drive.cutoff_ns), "s",
                     "drive: supply cut off", non_negative),
      real_parameter(kSupplyVoltage, "drive_supply_voltage_v", drive.supply_voltage_v, "V",
                     "drive: supply voltage while powered, and the rated voltage", positive),
      boolean_parameter(kSupplyConnected, "supply_voltage_connected", false,
                        "true: the input supply_voltage_v is the supply voltage; false: the "
                        "drive schedule is, and the input is ignored"),
      input(kShaftSpeedIn, "shaft_speed_radps"),
      input(kSupplyVoltageIn, "supply_voltage_v"),
      input(kDuty, "duty", 1.0),
      output(kShaftTorque, "shaft_torque_nm"),
      output(kShaftSpeed, "shaft_speed_radps"),
      output(kCurrent, "current_a"),
      output(kVoltage, "voltage_v"),
      output(kTorqueSpeedSlope, "torque_speed_slope_nm_per_radps"),
      output(kSupplyCurrent, "supply_current_a"),
  };
  def.make = make_motor;
  return finish(std::move(def));
}

}  // namespace

const Definition& motor_definition() {
  static const Definition definition = motor();
  return definition;
}

}  // namespace cosim::fmu_export
