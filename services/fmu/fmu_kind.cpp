// The fmu kind: the FMU's model description as ports and parameters, its instance as the
// component's model.
#include "fmu/fmu_kind.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <nlohmann/json.hpp>

#include "cosim/scenario_error.hpp"
#include "fmu/fmu_description.hpp"
#include "fmu/fmu_instance.hpp"

namespace cosim {
namespace {

/// A time in seconds as it is written in a scenario (0.42, not 0.42000000000000004).
std::string seconds(SimTimeNs time_ns) {
  char text[32];
  std::snprintf(text, sizeof text, "%.9g", static_cast<double>(time_ns) / 1e9);
  return text;
}

/// What every instance of one component shares: the FMU, its ports and its parameters.
struct FmuSpec {
  std::string path;
  std::string component;
  std::shared_ptr<const FmuDescription> description;
  std::vector<FmuStartValue> parameters;
  std::vector<const FmuVariable*> inputs;   ///< the interface's input order
  std::vector<const FmuVariable*> outputs;  ///< the interface's output order
  /// The inputs (indices into `inputs`) some output depends on directly: set before the
  /// outputs are read; the others are set only before the step.
  std::vector<std::size_t> feedthrough;
};

/// One vehicle's instance. At step n: the inputs the outputs depend on are set, the
/// outputs read (the row of step n); then every input is set and the FMU steps from
/// n·period to (n+1)·period.
class FmuComponent final : public ComponentModel {
 public:
  FmuComponent(std::shared_ptr<const FmuSpec> spec, std::size_t vehicle)
      : spec_(std::move(spec)),
        instance_(FmuInstance::open(
            spec_->path, spec_->description,
            vehicle == 0 ? spec_->component : spec_->component + "#" + std::to_string(vehicle),
            spec_->parameters)) {
    for (std::size_t i : spec_->feedthrough) feedthrough_.push_back(spec_->inputs[i]);
  }

  void outputs(const StepContext& at, const std::vector<double>& inputs,
               std::vector<double>& outputs) override {
    try {
      // The inputs some output depends on, those that are there: all of them when the
      // topic of those outputs is published; when only the outputs of the state are (the
      // early topic of an FMU with both), some may still be missing (NaN).
      arrived_.clear();
      arrived_values_.clear();
      for (std::size_t k = 0; k < feedthrough_.size(); ++k) {
        const double value = inputs[spec_->feedthrough[k]];
        if (std::isnan(value)) continue;
        arrived_.push_back(feedthrough_[k]);
        arrived_values_.push_back(value);
      }
      if (!arrived_.empty()) instance_->set(arrived_, arrived_values_);
      instance_->get(spec_->outputs, outputs);
    } catch (const FmuError& e) {
      throw FmuError("FMU " + spec_->component + " at step " + std::to_string(at.step) + ": " +
                     e.what());
    }
  }

  void advance(const StepContext& at, const std::vector<double>& inputs) override {
    const double time_s = static_cast<double>(at.time_ns) / 1e9;
    try {
      if (!spec_->inputs.empty()) instance_->set(spec_->inputs, inputs);
      instance_->do_step(time_s, at.step_s);
    } catch (const FmuError& e) {
      throw FmuError("FMU " + spec_->component + " at step " + std::to_string(at.step) +
                     " (t = " + seconds(at.time_ns) + " s): " + e.what());
    }
  }

 private:
  std::shared_ptr<const FmuSpec> spec_;
  std::unique_ptr<FmuInstance> instance_;
  std::vector<const FmuVariable*> feedthrough_;
  std::vector<const FmuVariable*> arrived_;
  std::vector<double> arrived_values_;
};

SignalType signal_type(FmuType type) {
  if (type == FmuType::boolean) return SignalType::boolean;
  return is_integer(type) ? SignalType::integer : SignalType::real;
}

std::string show(double x) { return nlohmann::json(x).dump(); }

/// A parameter's value from `parameters:` (checked against its type and its min/max).
double parameter_value(const Parameters& p, const std::string& key, const FmuVariable& v) {
  if (v.type == FmuType::boolean) return p.flag(key, v.start != 0.0) ? 1.0 : 0.0;
  NumberRange range;
  if (v.has_min) range.lo = v.min;
  if (v.has_max) range.hi = v.max;
  const double x = p.number(key, v.start, range);
  if (is_integer(v.type) && x != std::floor(x))
    p.fail(key, "must be a whole number (the FMU's " + v.name + " is " + to_string(v.type) +
                    "), got " + show(x));
  if (v.type == FmuType::float32 && std::isfinite(x) &&
      std::fabs(x) > std::numeric_limits<float>::max())
    p.fail(key, "out of the range of Float32");
  return x;
}

ComponentSetup configure_fmu(const Parameters& p, const KindContext& context) {
  const Parameters& own = *context.own;
  if (!own.has("fmu")) own.fail("", "missing `fmu` (the FMU file, relative to the scenario file)");
  const std::string given = own.text("fmu", "");
  if (given.empty()) own.fail("fmu", "must name an FMU file");
  const std::filesystem::path relative(given);
  // Absolute, so that every process that plays it (on this machine) finds the same file.
  const std::string path =
      std::filesystem::absolute(
          relative.is_absolute() ? relative : std::filesystem::path(context.base_dir) / relative)
          .lexically_normal()
          .string();
  auto spec = std::make_shared<FmuSpec>();
  spec->path = path;
  spec->component = context.component.component;
  try {
    spec->description = std::make_shared<const FmuDescription>(read_fmu_description(path));
  } catch (const FmuError& e) {
    own.fail("fmu", path + ": " + e.what());
  }
  const FmuDescription& d = *spec->description;

  // `parameters:` by the FMU's names (or their port spelling).
  std::vector<std::string> names;
  for (const FmuVariable* v : d.of(FmuCausality::parameter)) names.push_back(v->port);
  nlohmann::json resolved = nlohmann::json::object();
  for (const std::string& key : p.keys()) {
    const FmuVariable* v = d.find(fmu_port_name(key));
    if (v == nullptr || v->causality != FmuCausality::parameter) {
      const std::string what =
          v == nullptr ? "no variable of the FMU is named " + ticked(key)
                       : ticked(key) + " is an " +
                             (v->causality == FmuCausality::input ? "input" : "output") +
                             " of the FMU, not a parameter";
      const std::string hint = did_you_mean(key, names);
      p.fail(key,
             what + (hint.empty() ? " (its parameters: " +
                                        (names.empty() ? std::string("none") : join(names)) + ")"
                                  : hint));
    }
    spec->parameters.push_back({v, parameter_value(p, key, *v)});
  }
  for (const FmuVariable* v : d.of(FmuCausality::parameter)) {
    double value = v->start;
    for (const FmuStartValue& set : spec->parameters)
      if (set.variable == v) value = set.value;
    resolved[v->name] = value;
  }

  ComponentSetup setup;
  for (const FmuVariable* v : d.of(FmuCausality::input)) {
    InputSpec in = input_port(v->port, v->unit, v->description, v->has_start ? v->start : 0.0,
                              v->has_start ? show(v->start) + " (the FMU's start value)" : "0");
    in.type = signal_type(v->type);
    setup.interface.inputs.push_back(std::move(in));
    spec->inputs.push_back(v);
  }
  for (const FmuVariable* v : d.of(FmuCausality::output)) {
    OutputSpec out;
    out.name = v->port;
    out.unit = v->unit;
    out.type = signal_type(v->type);
    out.description = v->description;
    for (std::size_t input : v->depends_on) {
      out.depends_on.push_back(d.variables[input].port);
      for (std::size_t k = 0; k < spec->inputs.size(); ++k)
        if (spec->inputs[k] == &d.variables[input] &&
            std::find(spec->feedthrough.begin(), spec->feedthrough.end(), k) ==
                spec->feedthrough.end())
          spec->feedthrough.push_back(k);
    }
    setup.interface.outputs.push_back(std::move(out));
    spec->outputs.push_back(v);
  }
  std::sort(spec->feedthrough.begin(), spec->feedthrough.end());
  // One topic, NAME_state, with every output; an FMU with outputs of both kinds (of its
  // state alone, and depending on inputs of the step) also publishes the first in
  // NAME_early, at the start of the step, so that reading them waits for none of its
  // inputs (in a loop through its direct feedthrough, that wait would be an algebraic
  // loop). Connections read an output from the first topic that carries it.
  std::vector<std::string> early, all;
  for (const OutputSpec& out : setup.interface.outputs) {
    all.push_back(out.name);
    if (out.depends_on.empty()) early.push_back(out.name);
  }
  if (!early.empty() && early.size() < all.size()) {
    const std::string& name = context.component.component;
    setup.interface.topics = {{name + "_early", early, ""}, {name + "_state", all, ""}};
  }
  setup.parameters_json = resolved.dump();
  setup.metadata = {{"fmu", path},
                    {"model_name", d.model_name},
                    {"fmi_version", d.fmi_version},
                    {d.fmi_major == 2 ? "guid" : "instantiation_token", d.token},
                    {"generation_tool", d.generation_tool}};
  std::shared_ptr<const FmuSpec> shared = spec;
  setup.make_model = [shared](std::size_t vehicle) {
    return std::make_unique<FmuComponent>(shared, vehicle);
  };
  return setup;
}

}  // namespace

ComponentKind fmu_kind() {
  ComponentKind kind;
  kind.name = "fmu";
  kind.description = "an FMI 2.0 or 3.x co-simulation FMU (`fmu:` names the file)";
  kind.open_parameters = true;
  kind.component_keys = {"fmu"};
  kind.program = "fmu";
  kind.configure = configure_fmu;
  return kind;
}

}  // namespace cosim
