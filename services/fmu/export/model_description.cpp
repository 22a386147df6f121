#include "fmu/export/model_description.hpp"

#include <charconv>
#include <cstdint>
#include <cstdio>
#include <map>
#include <set>
#include <stdexcept>
#include <vector>

namespace cosim::fmu_export {
namespace {

/// SI base-unit exponents (and factor) of the units the kinds and parameters use; another
/// unit is declared by name only.
struct BaseUnit {
  int kg = 0, m = 0, s = 0, a = 0, rad = 0;
  double factor = 1.0;
};
const std::map<std::string, BaseUnit> kBaseUnits{
    {"m", {0, 1, 0, 0, 0}},
    {"m/s", {0, 1, -1, 0, 0}},
    {"m/s2", {0, 1, -2, 0, 0}},
    {"m2", {0, 2, 0, 0, 0}},
    {"kg", {1, 0, 0, 0, 0}},
    {"kg/m3", {1, -3, 0, 0, 0}},
    {"s", {0, 0, 1, 0, 0}},
    {"rad", {0, 0, 0, 0, 1}},
    {"deg", {0, 0, 0, 0, 1, 3.14159265358979323846 / 180.0}},
    {"rad/s", {0, 0, -1, 0, 1}},
    {"N", {1, 1, -2, 0, 0}},
    {"N.m", {1, 2, -2, 0, 0}},
    {"N.s", {1, 1, -1, 0, 0}},
    {"N.m.s/rad", {1, 2, -1, 0, -1}},
    {"V", {1, 2, -3, -1, 0}},
    {"A", {0, 0, 0, 1, 0}},
    {"A.h", {0, 0, 1, 1, 0, 3600.0}},
    {"Ohm", {1, 2, -3, -2, 0}},
    {"F", {-1, -2, 4, 2, 0}},
};

constexpr const char* kGuidMark = "@GUID@";

std::string escaped(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

/// The shortest text that reads back as `x` (xs:double).
std::string number(double x) {
  char text[32];
  const auto [end, error] = std::to_chars(text, text + sizeof text, x);
  if (error != std::errc()) throw std::runtime_error("cannot print a number");
  return std::string(text, end);
}

std::string attribute(const char* name, const std::string& value) {
  return std::string(" ") + name + "=\"" + escaped(value) + "\"";
}

/// 128 bits of FNV-1a (two 64-bit lanes of different offsets) as a GUID.
std::string guid_of(const std::string& text) {
  std::uint64_t a = 14695981039346656037ULL, b = 0x6c62272e07bb0142ULL;
  for (unsigned char c : text) {
    a = (a ^ c) * 1099511628211ULL;
    b = (b ^ c) * 1099511628211ULL;
    b ^= b >> 29;
  }
  char out[40];
  std::snprintf(out, sizeof out, "{%08x-%04x-%04x-%04x-%012llx}", static_cast<unsigned>(a >> 32),
                static_cast<unsigned>((a >> 16) & 0xffff), static_cast<unsigned>(a & 0xffff),
                static_cast<unsigned>(b >> 48),
                static_cast<unsigned long long>(b & 0xffffffffffffULL));
  return out;
}

const char* type_element(VariableType type) {
  switch (type) {
    case VariableType::real:
      return "Real";
    case VariableType::integer:
      return "Integer";
    case VariableType::boolean:
      return "Boolean";
  }
  return "Real";
}

std::string start_text(const Variable& v) {
  if (v.type == VariableType::boolean) return v.start != 0.0 ? "true" : "false";
  if (v.type == VariableType::integer) return std::to_string(static_cast<long long>(v.start));
  return number(v.start);
}

/// A port as the table names it and as the kind declares it.
struct Port {
  const Variable* variable;
  std::string unit;
  std::string description;
  std::vector<std::string> depends_on;  ///< the kind's input port names
};

}  // namespace

ModelDescription model_description(const Definition& d, const ComponentKind& kind,
                                   const ComponentInterface& ports) {
  auto fail = [&d](const std::string& what) {
    throw std::runtime_error(d.model_identifier + " (kind " + d.kind + "): " + what);
  };
  // The table's ports against the kind's: the same set, each input starting at its default.
  std::map<const Variable*, Port> port_of;
  std::set<std::string> inputs_seen, outputs_seen;
  for (const Variable& v : d.variables) {
    if (v.causality == Causality::input) {
      const InputSpec* in = ports.input(v.port);
      if (in == nullptr) fail("the kind has no input " + v.port);
      const double start = in->has_default ? in->default_value : 0.0;
      if (v.start != start)
        fail("input " + v.port + " starts at " + number(v.start) + ", the kind's default is " +
             number(start));
      std::string description = in->description;
      if (in->has_default) description += "; unconnected: " + in->default_text;
      port_of[&v] = Port{&v, in->unit, description, {}};
      inputs_seen.insert(v.port);
    } else if (v.causality == Causality::output) {
      const OutputSpec* out = ports.output(v.port);
      if (out == nullptr) fail("the kind has no output " + v.port);
      port_of[&v] = Port{&v, out->unit, out->description, out->depends_on};
      outputs_seen.insert(v.port);
    }
  }
  for (const InputSpec& in : ports.inputs)
    if (inputs_seen.count(in.name) == 0) fail("the kind's input " + in.name + " is not exported");
  for (const OutputSpec& out : ports.outputs)
    if (outputs_seen.count(out.name) == 0)
      fail("the kind's output " + out.name + " is not exported");

  // Indices (1-based, in ModelVariables order = value-reference order) of the inputs by
  // port name, and of the parameters.
  std::map<std::string, std::size_t> input_index;
  std::vector<std::size_t> parameter_indices;
  std::set<std::string> units;
  for (const Variable& v : d.variables) {
    const std::size_t index = v.value_reference + 1;
    if (v.causality == Causality::input) input_index[v.port] = index;
    if (v.causality == Causality::parameter) parameter_indices.push_back(index);
    const std::string& unit = v.causality == Causality::parameter ? v.unit : port_of[&v].unit;
    if (!unit.empty()) units.insert(unit);
  }

  std::string x = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  x += "<!-- Generated at build time by cosim-fmu-description (services/fmu/export) from the " +
       escaped(d.kind) + " kind's ports and the exported model's parameters. -->\n";
  x += "<fmiModelDescription" + attribute("fmiVersion", "2.0") +
       attribute("modelName", d.model_identifier) + attribute("guid", kGuidMark) +
       attribute("description", kind.description + ". " + d.note) +
       attribute("generationTool", "cosim (services/fmu/export)") +
       attribute("variableNamingConvention", "flat") + attribute("numberOfEventIndicators", "0") +
       ">\n";
  x += "  <CoSimulation" + attribute("modelIdentifier", d.model_identifier) +
       attribute("needsExecutionTool", "false") +
       attribute("canHandleVariableCommunicationStepSize", "true") +
       attribute("canInterpolateInputs", "false") + attribute("maxOutputDerivativeOrder", "0") +
       attribute("canRunAsynchronuously", "false") +
       attribute("canBeInstantiatedOnlyOncePerProcess", "false") +
       attribute("canNotUseMemoryManagementFunctions", "true") +
       attribute("canGetAndSetFMUstate", "false") + attribute("canSerializeFMUstate", "false") +
       attribute("providesDirectionalDerivative", "false") + "/>\n";

  x += "  <UnitDefinitions>\n";
  for (const std::string& unit : units) {
    const auto base = kBaseUnits.find(unit);
    if (base == kBaseUnits.end()) {
      x += "    <Unit" + attribute("name", unit) + "/>\n";
      continue;
    }
    const BaseUnit& b = base->second;
    std::string exponents;
    const std::pair<const char*, int> all[] = {
        {"kg", b.kg}, {"m", b.m}, {"s", b.s}, {"A", b.a}, {"rad", b.rad}};
    for (const auto& [name, exponent] : all)
      if (exponent != 0) exponents += attribute(name, std::to_string(exponent));
    if (b.factor != 1.0) exponents += attribute("factor", number(b.factor));
    x += "    <Unit" + attribute("name", unit) + "><BaseUnit" + exponents + "/></Unit>\n";
  }
  x += "  </UnitDefinitions>\n";

  x += "  <LogCategories>\n";
  for (const LogCategory& c : kLogCategories)
    x += "    <Category" + attribute("name", c.name) + attribute("description", c.description) +
         "/>\n";
  x += "  </LogCategories>\n";

  x += "  <DefaultExperiment" + attribute("startTime", "0");
  if (kind.default_period_ns > 0)
    x += attribute("stepSize", number(to_seconds(kind.default_period_ns)));
  x += "/>\n";

  x += "  <ModelVariables>\n";
  for (const Variable& v : d.variables) {
    const bool is_parameter = v.causality == Causality::parameter;
    const Port* port = is_parameter ? nullptr : &port_of[&v];
    x += "    <!-- index " + std::to_string(v.value_reference + 1) + " -->\n";
    x += "    <ScalarVariable" + attribute("name", v.name) +
         attribute("valueReference", std::to_string(v.value_reference)) +
         attribute("description", is_parameter ? v.description : port->description);
    if (is_parameter) {
      x += attribute("causality", "parameter") + attribute("variability", "fixed") +
           attribute("initial", "exact");
    } else if (v.causality == Causality::input) {
      x += attribute("causality", "input") + attribute("variability", "continuous");
    } else {
      x += attribute("causality", "output") + attribute("variability", "continuous") +
           attribute("initial", "calculated");
    }
    x += ">\n      <" + std::string(type_element(v.type));
    if (v.causality != Causality::output) x += attribute("start", start_text(v));
    const std::string& unit = is_parameter ? v.unit : port->unit;
    if (!unit.empty()) x += attribute("unit", unit);
    if (is_parameter && v.type != VariableType::boolean) {
      if (!std::isinf(v.range.lo)) x += attribute("min", number(v.range.lo));
      if (!std::isinf(v.range.hi)) x += attribute("max", number(v.range.hi));
    }
    x += "/>\n    </ScalarVariable>\n";
  }
  x += "  </ModelVariables>\n";

  // Outputs: the inputs of the same instant each depends on (the kind's depends_on; an
  // empty list: the state alone). Initial unknowns: those and every parameter.
  std::string outputs, initial;
  for (const Variable& v : d.variables) {
    if (v.causality != Causality::output) continue;
    std::set<std::size_t> inputs;
    for (const std::string& name : port_of[&v].depends_on) {
      const auto i = input_index.find(name);
      if (i == input_index.end()) fail("output " + v.port + " depends on an unknown input " + name);
      inputs.insert(i->second);
    }
    std::set<std::size_t> knowns(inputs);
    knowns.insert(parameter_indices.begin(), parameter_indices.end());
    auto list = [](const std::set<std::size_t>& indices) {
      std::string text;
      for (std::size_t i : indices) text += (text.empty() ? "" : " ") + std::to_string(i);
      return text;
    };
    const std::string index = attribute("index", std::to_string(v.value_reference + 1));
    outputs += "      <Unknown" + index + attribute("dependencies", list(inputs)) + "/>\n";
    initial += "      <Unknown" + index + attribute("dependencies", list(knowns)) + "/>\n";
  }
  x += "  <ModelStructure>\n    <Outputs>\n" + outputs + "    </Outputs>\n    <InitialUnknowns>\n" +
       initial + "    </InitialUnknowns>\n  </ModelStructure>\n";
  x += "</fmiModelDescription>\n";

  ModelDescription out;
  out.guid = guid_of(x);
  out.xml = x.replace(x.find(kGuidMark), std::string(kGuidMark).size(), out.guid);
  return out;
}

}  // namespace cosim::fmu_export
