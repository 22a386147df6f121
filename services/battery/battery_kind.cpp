// The battery kind: its ports, its parameters, its model behind them.
#include "battery/battery_kind.hpp"

#include <nlohmann/json.hpp>

#include "battery/battery_model.hpp"

namespace cosim {
namespace {

class BatteryComponent final : public ComponentModel {
 public:
  explicit BatteryComponent(const BatteryConfig& config) : model_(config) {}
  // One topic whose outputs depend on the current: outputs() may advance the model.
  void outputs(const StepContext& at, const std::vector<double>& inputs,
               std::vector<double>& outputs) override {
    const BatteryOutputs o = model_.step({inputs[0]}, at.step_s);
    outputs = {o.terminal_voltage_v,     o.soc,          o.current_a,
               o.open_circuit_voltage_v, o.rc_voltage_v, o.empty ? 1.0 : 0.0,
               o.full ? 1.0 : 0.0};
  }
  void advance(const StepContext&, const std::vector<double>&) override {}

 private:
  BatteryModel model_;
};

ComponentInterface battery_ports() {
  ComponentInterface i;
  i.inputs = {
      input_port("current_a", "A", "current drawn from the pack (> 0 discharges)", 0.0, "0")};
  const std::vector<std::string> current{"current_a"};
  i.outputs = {
      {"terminal_voltage_v", "V", SignalType::real, current, "V = OCV(SoC) - R0 I - V_RC"},
      {"soc", "1", SignalType::real, {}, "state of charge at this step"},
      {"current_a", "A", SignalType::real, current, "the current drawn at this step"},
      {"open_circuit_voltage_v", "V", SignalType::real, {}, "OCV(SoC)"},
      {"rc_voltage_v", "V", SignalType::real, {}, "voltage across the RC pair"},
      {"empty", "1", SignalType::real, {}, "1 once a discharge would take SoC below 0"},
      {"full", "1", SignalType::real, {}, "1 once a charge would take SoC above 1"},
  };
  return i;
}

}  // namespace

ComponentKind battery_kind() {
  ComponentKind kind;
  kind.name = "battery";
  kind.description = "equivalent-circuit pack: OCV(SoC) table, series resistance, one RC pair";
  kind.parameter_keys = {
      "ocv_soc",           "ocv_voltage_v",    "capacity_ah", "series_resistance_ohm",
      "rc_resistance_ohm", "rc_capacitance_f", "initial_soc"};
  kind.configure = [](const Parameters& p, const KindContext&) {
    BatteryConfig c;
    c.ocv_soc = p.numbers("ocv_soc", {});
    c.ocv_voltage_v = p.numbers("ocv_voltage_v", {});
    c.capacity_ah = p.required_number("capacity_ah", NumberRange::positive());
    c.series_resistance_ohm = p.number("series_resistance_ohm", 0.0, NumberRange::non_negative());
    c.rc_resistance_ohm = p.number("rc_resistance_ohm", 0.0, NumberRange::non_negative());
    c.rc_capacitance_f = p.number("rc_capacitance_f", 0.0, NumberRange::non_negative());
    c.initial_soc = p.number("initial_soc", c.initial_soc);
    p.check(c.validate());
    const nlohmann::json resolved{{"ocv_soc", c.ocv_soc},
                                  {"ocv_voltage_v", c.ocv_voltage_v},
                                  {"capacity_ah", c.capacity_ah},
                                  {"series_resistance_ohm", c.series_resistance_ohm},
                                  {"rc_resistance_ohm", c.rc_resistance_ohm},
                                  {"rc_capacitance_f", c.rc_capacitance_f},
                                  {"initial_soc", c.initial_soc}};
    return ComponentSetup{battery_ports(),
                          [c](std::size_t) { return std::make_unique<BatteryComponent>(c); },
                          resolved.dump(),
                          {},
                          {}};
  };
  return kind;
}

}  // namespace cosim
