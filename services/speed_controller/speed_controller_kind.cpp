// The speed_controller kind: its ports, its parameters, its model behind them.
#include "speed_controller/speed_controller_kind.hpp"

#include <nlohmann/json.hpp>

#include "speed_controller/speed_controller_model.hpp"

namespace cosim {
namespace {

class SpeedControllerComponent final : public ComponentModel {
 public:
  explicit SpeedControllerComponent(const SpeedControllerConfig& config) : model_(config) {}
  // One topic whose outputs depend on the measured speed: outputs() may advance the model.
  void outputs(const StepContext& at, const std::vector<double>& inputs,
               std::vector<double>& outputs) override {
    const SpeedControllerOutputs o = model_.step({inputs[0]}, to_seconds(at.time_ns), at.step_s);
    outputs = {o.duty, o.target_speed_mps, o.error_mps, o.integral};
  }
  void advance(const StepContext&, const std::vector<double>&) override {}

 private:
  SpeedControllerModel model_;
};

ComponentInterface speed_controller_ports() {
  ComponentInterface i;
  i.inputs = {input_port("measured_speed_mps", "m/s", "the speed to control")};
  const std::vector<std::string> measured{"measured_speed_mps"};
  i.outputs = {
      {"duty", "1", SignalType::real, measured, "PWM duty cycle, within the output limits"},
      {"target_speed_mps", "m/s", SignalType::real, {}, "the profile's target at this step"},
      {"error_mps", "m/s", SignalType::real, measured, "target - measured"},
      {"integral", "1", SignalType::real, {}, "the integrator used at this step"},
  };
  return i;
}

}  // namespace

ComponentKind speed_controller_kind() {
  ComponentKind kind;
  kind.name = "speed_controller";
  kind.description = "discrete PI controller from a measured speed to a PWM duty cycle";
  kind.parameter_keys = {"proportional_gain", "integral_gain",         "duty_min",
                         "duty_max",          "feedforward_duty",      "profile_time_s",
                         "profile_speed_mps", "profile_interpolation", "initial_integral"};
  kind.configure = [](const Parameters& p, const KindContext&) {
    SpeedControllerConfig c;
    c.proportional_gain = p.number("proportional_gain", c.proportional_gain);
    c.integral_gain = p.number("integral_gain", c.integral_gain);
    c.duty_min = p.number("duty_min", c.duty_min);
    c.duty_max = p.number("duty_max", c.duty_max);
    c.feedforward_duty = p.number("feedforward_duty", c.feedforward_duty);
    c.profile_time_s = p.numbers("profile_time_s", c.profile_time_s);
    c.profile_speed_mps = p.numbers("profile_speed_mps", c.profile_speed_mps);
    c.profile_interpolation =
        p.choice("profile_interpolation", "linear", {"linear", "hold"}) == "hold"
            ? ProfileInterpolation::hold
            : ProfileInterpolation::linear;
    c.initial_integral = p.number("initial_integral", c.initial_integral);
    p.check(c.validate());
    const nlohmann::json resolved{
        {"proportional_gain", c.proportional_gain},
        {"integral_gain", c.integral_gain},
        {"duty_min", c.duty_min},
        {"duty_max", c.duty_max},
        {"feedforward_duty", c.feedforward_duty},
        {"profile_time_s", c.profile_time_s},
        {"profile_speed_mps", c.profile_speed_mps},
        {"profile_interpolation",
         c.profile_interpolation == ProfileInterpolation::hold ? "hold" : "linear"},
        {"initial_integral", c.initial_integral}};
    return ComponentSetup{
        speed_controller_ports(),
        [c](std::size_t) { return std::make_unique<SpeedControllerComponent>(c); },
        resolved.dump(),
        {},
        {}};
  };
  return kind;
}

}  // namespace cosim
