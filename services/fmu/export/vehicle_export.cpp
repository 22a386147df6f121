// The vehicle kind's longitudinal dynamics (paper eq. 7-23, VehicleModel) as an FMU.
//
// Row n of the FMU (its outputs at t_n, after the inputs of step n are set) against the
// builtin vehicle's rows of step n, column for column and without a shift:
//   position_m, velocity_mps, shaft_speed_radps   = vehicle_kinematics row n (the state at
//       t_n, no feedthrough: what the motor and the terrain read at step n);
//   position_m, velocity_mps, acceleration_mps2, tractive_force_n, rolling_resistance_n,
//       grade_resistance_n, aero_drag_n, inertia_force_n   = vehicle_state row n (which
//       also holds the state at t_n, before the step: VehicleModel::step's outputs; the
//       forces feed through from the torque, slope and floor of step n).
// fmi2DoStep(t_n, h) is the builtin vehicle's step n: VehicleModel::step with the motor's
// torque and torque-speed slope and the terrain's slope and rolling coefficient of step n
// (the inputs as last set), so the state moves to t_n + h as the builtin one does.
//
// One torque input: the builtin vehicle adds its motors' tractive forces one by one, so
// several motors summed into this input give the same only up to rounding.
#include <memory>

#include "fmu/export/exported_model.hpp"
#include "motor/motor_model.hpp"
#include "vehicle/vehicle_config.hpp"
#include "vehicle/vehicle_model.hpp"

namespace cosim::fmu_export {
namespace {

enum Ref : unsigned {
  kMass,
  kGravity,
  kAirDensity,
  kFrontalArea,
  kDragCoefficient,
  kIntegrator,
  kInitialPosition,
  kInitialVelocity,
  kGearRatio,
  kEfficiency,
  kWheelRadius,
  // inputs
  kShaftTorque,
  kTorqueSpeedSlope,
  kSlope,
  kRollingCoefficient,
  // outputs
  kPosition,
  kVelocity,
  kShaftSpeed,
  kAcceleration,
  kTractiveForce,
  kRollingResistance,
  kGradeResistance,
  kAeroDrag,
  kInertiaForce,
};

VehicleInputs inputs_of(const Values& v) {
  return VehicleInputs{v[kShaftTorque], v[kTorqueSpeedSlope], v[kSlope], v[kRollingCoefficient]};
}

class VehicleExport final : public ExportedModel {
 public:
  explicit VehicleExport(const VehicleConfig& config)
      : drivetrain_(config.drivetrain), model_(config, config.drivetrain) {}

  void outputs(Values& v, double) const override {
    // As VehicleParticipant: the kinematics from the state, the forces as step() gives them.
    v[kPosition] = model_.position_m();
    v[kVelocity] = model_.velocity_mps();
    v[kShaftSpeed] = shaft_speed_radps(drivetrain_, model_.velocity_mps());
    const VehicleForces f = model_.forces(inputs_of(v));
    v[kAcceleration] = f.acceleration_mps2;
    v[kTractiveForce] = f.tractive_force_n;
    v[kRollingResistance] = f.rolling_resistance_n;
    v[kGradeResistance] = f.grade_resistance_n;
    v[kAeroDrag] = f.aero_drag_n;
    v[kInertiaForce] = f.inertia_force_n;
  }
  void advance(const Values& v, double, double step_s) override {
    model_.step(inputs_of(v), step_s);
  }

 private:
  DrivetrainConfig drivetrain_;
  VehicleModel model_;
};

std::unique_ptr<ExportedModel> make_vehicle(const Values& v) {
  VehicleConfig c;
  c.mass_kg = v[kMass];
  c.gravity_mps2 = v[kGravity];
  c.air_density_kgpm3 = v[kAirDensity];
  c.frontal_area_m2 = v[kFrontalArea];
  c.drag_coefficient = v[kDragCoefficient];
  c.integrator = v[kIntegrator] == 1.0 ? Integrator::rk4 : Integrator::euler;
  c.initial_position_m = v[kInitialPosition];
  c.initial_velocity_mps = v[kInitialVelocity];
  c.drivetrain.gear_ratio = v[kGearRatio];
  c.drivetrain.efficiency = v[kEfficiency];
  c.drivetrain.wheel_radius_m = v[kWheelRadius];
  return std::make_unique<VehicleExport>(c);
}

Definition vehicle() {
  const VehicleConfig c;  // the kind's defaults: Table 1
  const DrivetrainConfig& d = c.drivetrain;
  const NumberRange positive = NumberRange::positive(), non_negative = NumberRange::non_negative();
  Definition def;
  def.model_identifier = "cosim_vehicle";
  def.kind = "vehicle";
  def.note = "Outputs at a communication point: the state there and the forces of its inputs.";
  def.variables = {
      real_parameter(kMass, "mass_kg", c.mass_kg, "kg", "m", positive),
      real_parameter(kGravity, "gravity_mps2", c.gravity_mps2, "m/s2", "g", positive),
      real_parameter(kAirDensity, "air_density_kgpm3", c.air_density_kgpm3, "kg/m3", "rho (eq. 8)",
                     non_negative),
      real_parameter(kFrontalArea, "frontal_area_m2", c.frontal_area_m2, "m2",
                     "A_f; 0 makes drag vanish as in the paper", non_negative),
      real_parameter(kDragCoefficient, "drag_coefficient", c.drag_coefficient, "1", "C_d",
                     non_negative),
      integer_parameter(kIntegrator, "integrator", c.integrator == Integrator::rk4 ? 1 : 0,
                        "0: euler (eq. 19-20), 1: rk4", NumberRange::closed(0.0, 1.0)),
      real_parameter(kInitialPosition, "initial_position_m", c.initial_position_m, "m", "x(0)"),
      real_parameter(kInitialVelocity, "initial_velocity_mps", c.initial_velocity_mps, "m/s",
                     "v(0)", non_negative),
      real_parameter(kGearRatio, "gear_ratio", d.gear_ratio, "1", "drivetrain: G", positive),
      real_parameter(kEfficiency, "efficiency", d.efficiency, "1", "drivetrain: eta",
                     NumberRange::left_open(0.0, 1.0)),
      real_parameter(kWheelRadius, "wheel_radius_m", d.wheel_radius_m, "m", "drivetrain: r",
                     positive),
      input(kShaftTorque, "shaft_torque_nm"),
      input(kTorqueSpeedSlope, "torque_speed_slope_nm_per_radps"),
      input(kSlope, "slope_rad"),
      input(kRollingCoefficient, "rolling_coefficient"),
      output(kPosition, "position_m"),
      output(kVelocity, "velocity_mps"),
      output(kShaftSpeed, "shaft_speed_radps"),
      output(kAcceleration, "acceleration_mps2"),
      output(kTractiveForce, "tractive_force_n"),
      output(kRollingResistance, "rolling_resistance_n"),
      output(kGradeResistance, "grade_resistance_n"),
      output(kAeroDrag, "aero_drag_n"),
      output(kInertiaForce, "inertia_force_n"),
  };
  def.make = make_vehicle;
  return finish(std::move(def));
}

}  // namespace

const Definition& vehicle_definition() {
  static const Definition definition = vehicle();
  return definition;
}

}  // namespace cosim::fmu_export
