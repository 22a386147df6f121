// The battery kind's equivalent-circuit pack (BatteryModel) as an FMU. Row n of the FMU
// (after the current of step n is set) is what BatteryModel::step returns at step n, i.e.
// the battery's <component>_state row n; fmi2DoStep advances SoC and V_RC with that
// current held, as the same step() does.
//
// The OCV table (`ocv_soc`, `ocv_voltage_v`) becomes a fixed number of breakpoints (FMI
// 2.0 has no arrays): ocv_point_count of them are used, ocv_<i>_soc and ocv_<i>_voltage_v.
// Defaults: the kind's where it has one; the kind requires the table and capacity_ah, so
// those are the 2 Ah pack of configs/examples/observed_flat.yaml.
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "battery/battery_model.hpp"
#include "fmu/export/exported_model.hpp"

namespace cosim::fmu_export {
namespace {

constexpr unsigned kPoints = 8;  // the most OCV breakpoints

enum Ref : unsigned {
  kPointCount,
  kFirstPoint,  // ocv_<i>_soc, ocv_<i>_voltage_v, i = 1..kPoints
  kCapacity = kFirstPoint + 2 * kPoints,
  kSeriesResistance,
  kRcResistance,
  kRcCapacitance,
  kInitialSoc,
  // input
  kCurrentIn,
  // outputs
  kTerminalVoltage,
  kSoc,
  kCurrent,
  kOpenCircuitVoltage,
  kRcVoltage,
  kEmpty,
  kFull,
};

constexpr unsigned soc_ref(unsigned i) { return kFirstPoint + 2 * i; }
constexpr unsigned voltage_ref(unsigned i) { return kFirstPoint + 2 * i + 1; }

/// The pack of configs/examples/observed_flat.yaml, for what the kind has no default for.
const std::vector<double> kDefaultSoc{0.0, 0.2, 0.8, 1.0};
const std::vector<double> kDefaultVoltage{5.4, 5.9, 6.2, 6.5};
constexpr double kDefaultCapacityAh = 2.0;

void write(const BatteryOutputs& o, Values& v) {
  // In BatteryComponent's order (battery_kind.cpp): the flags as 1 or 0.
  v[kTerminalVoltage] = o.terminal_voltage_v;
  v[kSoc] = o.soc;
  v[kCurrent] = o.current_a;
  v[kOpenCircuitVoltage] = o.open_circuit_voltage_v;
  v[kRcVoltage] = o.rc_voltage_v;
  v[kEmpty] = o.empty ? 1.0 : 0.0;
  v[kFull] = o.full ? 1.0 : 0.0;
}

class BatteryExport final : public ExportedModel {
 public:
  explicit BatteryExport(const BatteryConfig& config) : model_(config) {}
  void outputs(Values& v, double) const override {
    // step() gives the outputs at the step's instant before it advances (they do not depend
    // on the step's length): a copy takes them, leaving the state where it is.
    BatteryModel probe = model_;
    write(probe.step({v[kCurrentIn]}, 0.0), v);
  }
  void advance(const Values& v, double, double step_s) override {
    model_.step({v[kCurrentIn]}, step_s);
  }

 private:
  BatteryModel model_;
};

std::unique_ptr<ExportedModel> make_battery(const Values& v) {
  BatteryConfig c;
  const auto count = static_cast<unsigned>(v[kPointCount]);
  for (unsigned i = 0; i < count; ++i) {
    c.ocv_soc.push_back(v[soc_ref(i)]);
    c.ocv_voltage_v.push_back(v[voltage_ref(i)]);
  }
  c.capacity_ah = v[kCapacity];
  c.series_resistance_ohm = v[kSeriesResistance];
  c.rc_resistance_ohm = v[kRcResistance];
  c.rc_capacitance_f = v[kRcCapacitance];
  c.initial_soc = v[kInitialSoc];
  const std::string problem = c.validate();  // "ocv_soc: ...", named by the kind's keys
  if (!problem.empty()) throw std::invalid_argument(problem);
  return std::make_unique<BatteryExport>(c);
}

Definition battery() {
  const BatteryConfig c;  // the kind's defaults
  const NumberRange non_negative = NumberRange::non_negative();
  Definition def;
  def.model_identifier = "cosim_battery";
  def.kind = "battery";
  def.note = "OCV table of up to " + std::to_string(kPoints) +
             " breakpoints (ocv_point_count of them used).";
  def.variables.push_back(
      integer_parameter(kPointCount, "ocv_point_count", static_cast<int>(kDefaultSoc.size()),
                        "how many OCV breakpoints are used", NumberRange::closed(2.0, kPoints)));
  for (unsigned i = 0; i < kPoints; ++i) {
    const std::string n = std::to_string(i + 1);
    const bool given = i < kDefaultSoc.size();
    def.variables.push_back(real_parameter(soc_ref(i), "ocv_" + n + "_soc",
                                           given ? kDefaultSoc[i] : 0.0, "1",
                                           "OCV breakpoint " + n +
                                               ": SoC (strictly increasing, "
                                               "the first 0, the last used 1)"));
    def.variables.push_back(real_parameter(voltage_ref(i), "ocv_" + n + "_voltage_v",
                                           given ? kDefaultVoltage[i] : 0.0, "V",
                                           "OCV breakpoint " + n + ": open-circuit voltage"));
  }
  def.variables.push_back(real_parameter(kCapacity, "capacity_ah", kDefaultCapacityAh, "A.h",
                                         "C_Ah", NumberRange::positive()));
  def.variables.push_back(real_parameter(kSeriesResistance, "series_resistance_ohm",
                                         c.series_resistance_ohm, "Ohm", "R0", non_negative));
  def.variables.push_back(real_parameter(kRcResistance, "rc_resistance_ohm", c.rc_resistance_ohm,
                                         "Ohm", "R1; 0: no RC pair", non_negative));
  def.variables.push_back(real_parameter(kRcCapacitance, "rc_capacitance_f", c.rc_capacitance_f,
                                         "F", "C1 (> 0 when R1 > 0)", non_negative));
  def.variables.push_back(real_parameter(kInitialSoc, "initial_soc", c.initial_soc, "1", "SoC(0)",
                                         NumberRange::closed(0.0, 1.0)));
  def.variables.push_back(input(kCurrentIn, "current_a"));
  for (const auto& [ref, port] : std::vector<std::pair<unsigned, const char*>>{
           {kTerminalVoltage, "terminal_voltage_v"},
           {kSoc, "soc"},
           {kCurrent, "current_a"},
           {kOpenCircuitVoltage, "open_circuit_voltage_v"},
           {kRcVoltage, "rc_voltage_v"},
           {kEmpty, "empty"},
           {kFull, "full"}})
    def.variables.push_back(output(ref, port));
  def.make = make_battery;
  return finish(std::move(def));
}

}  // namespace

const Definition& battery_definition() {
  static const Definition definition = battery();
  return definition;
}

}  // namespace cosim::fmu_export
