#pragma once
// The project's models as FMI 2.0 co-simulation FMUs: the small C++ interface between one
// generic FMI 2.0 adapter (fmi2_slave.cpp) and a file per model (<kind>_export.cpp) that
// maps the model's plain C++ class (services/<kind>/<kind>_model.*) to variables.
//
// A model is a table of variables, indexed by value reference, and a factory: from the
// parameters (the table's values when initialization ends) it makes an ExportedModel, which
// computes the outputs from its state and the inputs, and advances over a communication
// step. The adapter holds one instance's values; the model holds one instance's state.
//
// Ports (inputs and outputs) are the component kind's: the model names them by the kind's
// port names, and their units, descriptions and direct feedthrough come from the kind's
// ComponentInterface when the model description is generated (model_description.cpp).
// Parameters carry their own unit, description, start value and accepted range.
//
// Timing (what the importer does, services/fmu): at the communication point t_n the master
// sets the inputs of step n and reads the outputs (the values at t_n: the state, and the
// direct feedthrough of the inputs just set), then fmi2DoStep(t_n, h) advances to t_n + h
// with those inputs held. ExportedModel::outputs is therefore called lazily, whenever an
// output is read after an input (or the time) changed, and must not move the state.
//
// Plain C++: no FMI types here, no DDS.
#include <cmath>
#include <cstddef>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "cosim/parameters.hpp"
#include "cosim/sim_time.hpp"

namespace cosim::fmu_export {

enum class Causality { parameter, input, output };
enum class VariableType { real, integer, boolean };

struct Variable {
  unsigned value_reference = 0;  ///< its index in the table
  Causality causality = Causality::parameter;
  /// As the FMU names it: a parameter's key, or the port's name, except that an input
  /// sharing its name with an output of the same kind is named `<port>_in` (FMI names are
  /// unique; the output keeps the name of the recorded column).
  std::string name;
  std::string port;  ///< inputs and outputs: the kind's port name; "" for a parameter
  VariableType type = VariableType::real;
  double start = 0.0;  ///< parameters and inputs (an input's must be the kind's default)
  // Parameters only (a port's come from the kind):
  std::string unit;  ///< "" for Integer and Boolean parameters
  std::string description;
  NumberRange range;  ///< what initialization accepts
};

/// Values of one instance, by value reference: Real as is, Integer as a whole number,
/// Boolean as 0 or 1.
using Values = std::vector<double>;

/// One instance's model: the project's plain C++ model behind the table.
class ExportedModel {
 public:
  virtual ~ExportedModel() = default;
  /// Writes every output into `values` at the communication point `time_s`, from the
  /// state and the inputs in `values`. Must not change the state.
  virtual void outputs(Values& values, double time_s) const = 0;
  /// Advances the state from `time_s` to `time_s + step_s` with the inputs in `values`.
  virtual void advance(const Values& values, double time_s, double step_s) = 0;
};

struct Definition {
  std::string model_identifier;  ///< names the binary and the FMU (cosim_<kind>)
  std::string kind;              ///< the registered component kind whose ports it carries
  std::string note;              ///< what the model description adds to the kind's description
  std::vector<Variable> variables;
  /// The model from the parameters in `values` (already within their ranges); throws
  /// std::invalid_argument("KEY: problem") when they do not go together.
  std::function<std::unique_ptr<ExportedModel>(const Values& values)> make;

  /// Every variable's start value.
  Values start_values() const;
};

// Table entries, in value-reference order (finish() checks it).
Variable real_parameter(unsigned value_reference, std::string name, double start, std::string unit,
                        std::string description, NumberRange range = {});
Variable integer_parameter(unsigned value_reference, std::string name, int start,
                           std::string description, NumberRange range);
Variable boolean_parameter(unsigned value_reference, std::string name, bool start,
                           std::string description);
/// `start`: the kind's default for the input (0 when it has none).
Variable input(unsigned value_reference, std::string port, double start = 0.0);
Variable output(unsigned value_reference, std::string port);

/// Checks the table (value references 0..n-1 in order, names unique, parameters' starts in
/// their ranges) and names the inputs that share a name with an output `<port>_in`.
/// Throws std::logic_error: a wrong table is a programming error.
Definition finish(Definition definition);

/// "" when every parameter in `values` is within its range and whole where Integer, else
/// "NAME: must be > 0, got -1" for the first that is not.
std::string check_parameters(const Definition& definition, const Values& values);

/// The log categories of every exported FMU (its model description's LogCategories).
struct LogCategory {
  const char* name;
  const char* description;
};
inline constexpr LogCategory kLogCategories[] = {
    {"logStatusError", "errors: refused calls and unusable parameters (on from instantiation)"},
    {"logCalls", "each FMI function called (with debug logging on)"},
};

/// A time in seconds as whole nanoseconds, rounded as the scenario loader rounds its
/// seconds (so that a schedule compares as the builtin components compare it).
inline SimTimeNs to_nanoseconds(double seconds) {
  return static_cast<SimTimeNs>(std::round(seconds * 1e9));
}

/// The four exported models (each in its <kind>_export.cpp).
const Definition& motor_definition();
const Definition& vehicle_definition();
const Definition& terrain_definition();
const Definition& battery_definition();

}  // namespace cosim::fmu_export
