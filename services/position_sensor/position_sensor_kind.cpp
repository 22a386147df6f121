// The position_sensor kind: its ports, its parameters, its model behind them.
#include "position_sensor/position_sensor_kind.hpp"

#include <nlohmann/json.hpp>

#include "position_sensor/position_sensor_model.hpp"

namespace cosim {
namespace {

class PositionSensorComponent final : public ComponentModel {
 public:
  PositionSensorComponent(const PositionSensorConfig& config, std::size_t vehicle_index)
      : model_(config, vehicle_index) {}
  // One topic whose outputs depend on the position: outputs() may advance the model.
  void outputs(const StepContext& at, const std::vector<double>& inputs,
               std::vector<double>& outputs) override {
    const PositionSensorOutputs o = model_.step({inputs[0]}, at.step_s);
    outputs = {o.measured_position_m, o.estimated_speed_mps};
  }
  void advance(const StepContext&, const std::vector<double>&) override {}

 private:
  PositionSensorModel model_;
};

ComponentInterface position_sensor_ports() {
  ComponentInterface i;
  i.inputs = {input_port("position_m", "m", "the true position")};
  const std::vector<std::string> position{"position_m"};
  i.outputs = {
      {"measured_position_m", "m", SignalType::real, position,
       "the position with seeded Gaussian noise, quantised"},
      {"estimated_speed_mps", "m/s", SignalType::real, position,
       "backward difference of measured positions, low-pass filtered"},
  };
  return i;
}

}  // namespace

ComponentKind position_sensor_kind() {
  ComponentKind kind;
  kind.name = "position_sensor";
  kind.description =
      "the paper's camera: position with seeded noise and quantisation, and a "
      "speed estimate";
  kind.parameter_keys = {"noise_std_m", "resolution_m", "speed_filter_time_constant_s",
                         "initial_speed_mps", "seed"};
  kind.configure = [](const Parameters& p, const KindContext&) {
    PositionSensorConfig c;
    c.noise_std_m = p.number("noise_std_m", c.noise_std_m);
    c.resolution_m = p.number("resolution_m", c.resolution_m);
    c.speed_filter_time_constant_s =
        p.number("speed_filter_time_constant_s", c.speed_filter_time_constant_s);
    c.initial_speed_mps = p.number("initial_speed_mps", c.initial_speed_mps);
    c.seed = p.whole_number("seed", c.seed);
    p.check(c.validate());
    const nlohmann::json resolved{{"noise_std_m", c.noise_std_m},
                                  {"resolution_m", c.resolution_m},
                                  {"speed_filter_time_constant_s", c.speed_filter_time_constant_s},
                                  {"initial_speed_mps", c.initial_speed_mps},
                                  {"seed", c.seed}};
    return ComponentSetup{
        position_sensor_ports(),
        [c](std::size_t vehicle) { return std::make_unique<PositionSensorComponent>(c, vehicle); },
        resolved.dump(),
        {},
        {}};
  };
  return kind;
}

}  // namespace cosim
