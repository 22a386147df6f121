#include "fmu/export/exported_model.hpp"

#include <set>
#include <sstream>
#include <stdexcept>
#include <utility>

namespace cosim::fmu_export {
namespace {

std::string show(double x) {
  std::ostringstream text;
  text.precision(12);
  text << x;
  return text.str();
}

bool within(const NumberRange& r, double x) {
  const bool above = r.lo_open ? x > r.lo : x >= r.lo;
  const bool below = r.hi_open ? x < r.hi : x <= r.hi;
  return above && below;
}

/// As the scenario loader says it: "> 0", ">= 0", "in (0, 1]", "finite".
std::string describe(const NumberRange& r) {
  const bool no_lo = std::isinf(r.lo), no_hi = std::isinf(r.hi);
  if (no_lo && no_hi) return "finite";
  if (no_hi) return (r.lo_open ? "> " : ">= ") + show(r.lo);
  if (no_lo) return (r.hi_open ? "< " : "<= ") + show(r.hi);
  return std::string("in ") + (r.lo_open ? "(" : "[") + show(r.lo) + ", " + show(r.hi) +
         (r.hi_open ? ")" : "]");
}

Variable port_variable(unsigned value_reference, Causality causality, std::string port,
                       double start) {
  Variable v;
  v.value_reference = value_reference;
  v.causality = causality;
  v.name = port;
  v.port = std::move(port);
  v.start = start;
  return v;
}

/// The problem with `value` for parameter `v`, or "".
std::string parameter_problem(const Variable& v, double value) {
  if (v.type == VariableType::boolean)
    return value == 0.0 || value == 1.0 ? "" : "must be true or false";
  if (!std::isfinite(value)) return "must be a finite number, got " + show(value);
  if (v.type == VariableType::integer && value != std::floor(value))
    return "must be a whole number, got " + show(value);
  if (!within(v.range, value)) return "must be " + describe(v.range) + ", got " + show(value);
  return "";
}

}  // namespace

Values Definition::start_values() const {
  Values values;
  values.reserve(variables.size());
  for (const Variable& v : variables) values.push_back(v.start);
  return values;
}

Variable real_parameter(unsigned value_reference, std::string name, double start, std::string unit,
                        std::string description, NumberRange range) {
  Variable v;
  v.value_reference = value_reference;
  v.name = std::move(name);
  v.start = start;
  v.unit = std::move(unit);
  v.description = std::move(description);
  v.range = range;
  return v;
}

Variable integer_parameter(unsigned value_reference, std::string name, int start,
                           std::string description, NumberRange range) {
  Variable v =
      real_parameter(value_reference, std::move(name), start, "", std::move(description), range);
  v.type = VariableType::integer;
  return v;
}

Variable boolean_parameter(unsigned value_reference, std::string name, bool start,
                           std::string description) {
  Variable v = real_parameter(value_reference, std::move(name), start ? 1.0 : 0.0, "",
                              std::move(description));
  v.type = VariableType::boolean;
  return v;
}

Variable input(unsigned value_reference, std::string port, double start) {
  return port_variable(value_reference, Causality::input, std::move(port), start);
}

Variable output(unsigned value_reference, std::string port) {
  return port_variable(value_reference, Causality::output, std::move(port), 0.0);
}

Definition finish(Definition d) {
  auto fail = [&d](const std::string& what) {
    throw std::logic_error("exported model " + d.model_identifier + ": " + what);
  };
  std::set<std::string> outputs;
  for (const Variable& v : d.variables)
    if (v.causality == Causality::output) outputs.insert(v.port);
  std::set<std::string> names;
  for (std::size_t i = 0; i < d.variables.size(); ++i) {
    Variable& v = d.variables[i];
    if (v.value_reference != i)
      fail(v.name + " has value reference " + std::to_string(v.value_reference) + ", expected " +
           std::to_string(i));
    if (v.causality == Causality::input && outputs.count(v.port) > 0) v.name = v.port + "_in";
    if (!names.insert(v.name).second) fail("two variables are named " + v.name);
    if (v.causality == Causality::parameter) {
      const std::string problem = parameter_problem(v, v.start);
      if (!problem.empty()) fail("the start value of " + v.name + " " + problem);
    }
  }
  if (!d.make) fail("no factory");
  return d;
}

std::string check_parameters(const Definition& d, const Values& values) {
  for (const Variable& v : d.variables) {
    if (v.causality != Causality::parameter) continue;
    const std::string problem = parameter_problem(v, values[v.value_reference]);
    if (!problem.empty()) return v.name + ": " + problem;
  }
  return "";
}

}  // namespace cosim::fmu_export
