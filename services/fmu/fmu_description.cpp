#include "fmu/fmu_description.hpp"

#include <tinyxml2.h>
#include <zip.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <map>
#include <memory>
#include <set>

#include "fmu/fmu_archive.hpp"

namespace cosim {

const char* to_string(FmuType type) {
  switch (type) {
    case FmuType::float64:
      return "Float64";
    case FmuType::float32:
      return "Float32";
    case FmuType::int8:
      return "Int8";
    case FmuType::uint8:
      return "UInt8";
    case FmuType::int16:
      return "Int16";
    case FmuType::uint16:
      return "UInt16";
    case FmuType::int32:
      return "Int32";
    case FmuType::uint32:
      return "UInt32";
    case FmuType::int64:
      return "Int64";
    case FmuType::uint64:
      return "UInt64";
    case FmuType::boolean:
      return "Boolean";
  }
  return "?";
}

bool is_integer(FmuType type) {
  return type != FmuType::float64 && type != FmuType::float32 && type != FmuType::boolean;
}

std::string fmu_port_name(const std::string& name) {
  std::string out;
  for (char c : name) {
    const bool plain = std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_';
    out += plain && static_cast<unsigned char>(c) < 128 ? c : '_';
  }
  if (out.empty() || std::isdigit(static_cast<unsigned char>(out[0])) != 0) out = "_" + out;
  return out;
}

const FmuVariable* FmuDescription::find(const std::string& port) const {
  for (const FmuVariable& v : variables)
    if (v.port == port) return &v;
  return nullptr;
}

std::vector<const FmuVariable*> FmuDescription::of(FmuCausality causality) const {
  std::vector<const FmuVariable*> out;
  for (const FmuVariable& v : variables)
    if (v.causality == causality) out.push_back(&v);
  return out;
}

namespace {

using tinyxml2::XMLElement;

std::string attribute(const XMLElement* e, const char* name, const std::string& fallback = "") {
  const char* value = e->Attribute(name);
  return value == nullptr ? fallback : value;
}

/// Where a variable is declared, for messages: `variable "x" (line 12)`.
std::string where(const XMLElement* e, const std::string& name) {
  return "variable \"" + name + "\" (modelDescription.xml line " + std::to_string(e->GetLineNum()) +
         ")";
}

double number(const XMLElement* e, const char* key, const std::string& name, FmuType type) {
  const std::string text = attribute(e, key);
  if (type == FmuType::boolean) {
    if (text == "true" || text == "1") return 1.0;
    if (text == "false" || text == "0") return 0.0;
    throw FmuError(where(e, name) + ": " + key + "=\"" + text + "\" is not a Boolean");
  }
  char* end = nullptr;
  errno = 0;
  const double value = std::strtod(text.c_str(), &end);
  if (text.empty() || end == text.c_str() || *end != '\0' || errno == ERANGE ||
      !std::isfinite(value))
    throw FmuError(where(e, name) + ": " + key + "=\"" + text + "\" is not a number");
  return value;
}

/// The FMI 3.0 element names of the supported types; FMI 2.0 maps Real, Integer, Boolean.
const std::map<std::string, FmuType> kFmi3Types{
    {"Float64", FmuType::float64}, {"Float32", FmuType::float32}, {"Int8", FmuType::int8},
    {"UInt8", FmuType::uint8},     {"Int16", FmuType::int16},     {"UInt16", FmuType::uint16},
    {"Int32", FmuType::int32},     {"UInt32", FmuType::uint32},   {"Int64", FmuType::int64},
    {"UInt64", FmuType::uint64},   {"Boolean", FmuType::boolean}};
const std::map<std::string, FmuType> kFmi2Types{
    {"Real", FmuType::float64}, {"Integer", FmuType::int32}, {"Boolean", FmuType::boolean}};

FmuCausality causality_of(const std::string& text) {
  if (text == "parameter") return FmuCausality::parameter;
  if (text == "input") return FmuCausality::input;
  if (text == "output") return FmuCausality::output;
  return FmuCausality::other;
}

/// The units of the declared types (TypeDefinitions), by type name.
std::map<std::string, std::string> declared_units(const XMLElement* root, int major) {
  std::map<std::string, std::string> units;
  const XMLElement* types = root->FirstChildElement("TypeDefinitions");
  if (types == nullptr) return units;
  for (const XMLElement* t = types->FirstChildElement(); t != nullptr;
       t = t->NextSiblingElement()) {
    if (major == 2) {  // <SimpleType name="..."><Real unit="..."/></SimpleType>
      const XMLElement* real = t->FirstChildElement("Real");
      if (real != nullptr && real->Attribute("unit") != nullptr)
        units[attribute(t, "name")] = attribute(real, "unit");
    } else if (t->Attribute("unit") != nullptr) {  // <Float64Type name="..." unit="..."/>
      units[attribute(t, "name")] = attribute(t, "unit");
    }
  }
  return units;
}

/// Reads one variable: FMI 2.0's ScalarVariable (its type a child element) or an FMI 3.0
/// typed element. Returns false for a variable the component does not use (locals...).
bool read_variable(const XMLElement* e, int major, const std::map<std::string, std::string>& units,
                   FmuVariable& v) {
  v.name = attribute(e, "name");
  if (v.name.empty())
    throw FmuError("a variable without a name (line " + std::to_string(e->GetLineNum()) + ")");
  const std::string causality = attribute(e, "causality", "local");
  v.causality = causality_of(causality);
  if (v.causality == FmuCausality::other) return false;
  v.port = fmu_port_name(v.name);
  v.description = attribute(e, "description");
  const XMLElement* typed = e;
  std::string type_name = e->Name();
  if (major == 2) {
    typed = e->FirstChildElement();
    if (typed == nullptr) throw FmuError(where(e, v.name) + ": no type element");
    type_name = typed->Name();
  }
  const auto& types = major == 2 ? kFmi2Types : kFmi3Types;
  const auto type = types.find(type_name);
  if (type == types.end())
    throw FmuError(where(e, v.name) + " (causality " + causality + ") is of type " + type_name +
                   ", which is not supported (supported: " +
                   (major == 2 ? std::string("Real, Integer, Boolean")
                               : std::string("Float32, Float64, Int8...UInt64, Boolean")) +
                   ")");
  if (major == 3 && e->FirstChildElement("Dimension") != nullptr)
    throw FmuError(where(e, v.name) + " is an array, which is not supported");
  v.type = type->second;
  const std::string reference = attribute(e, "valueReference");
  char* end = nullptr;
  const unsigned long vr = std::strtoul(reference.c_str(), &end, 10);
  if (reference.empty() || *end != '\0' || vr > 0xFFFFFFFFul)
    throw FmuError(where(e, v.name) + ": valueReference=\"" + reference + "\" is not a number");
  v.value_reference = static_cast<std::uint32_t>(vr);
  v.variability = attribute(e, "variability",
                            major == 2 && v.type == FmuType::float64 ? "continuous" : "discrete");
  if (typed->Attribute("start") != nullptr) {
    v.has_start = true;
    v.start = number(typed, "start", v.name, v.type);
  }
  if (v.type != FmuType::boolean) {
    if (typed->Attribute("min") != nullptr) {
      v.has_min = true;
      v.min = number(typed, "min", v.name, v.type);
    }
    if (typed->Attribute("max") != nullptr) {
      v.has_max = true;
      v.max = number(typed, "max", v.name, v.type);
    }
  }
  if (v.type == FmuType::float64 || v.type == FmuType::float32) {
    v.unit = attribute(typed, "unit");
    if (v.unit.empty()) {
      const auto declared = units.find(attribute(typed, "declaredType"));
      if (declared != units.end()) v.unit = declared->second;
    }
  }
  return true;
}

/// ModelStructure's outputs: FMI 2.0 `<Outputs><Unknown index dependencies>` (1-based
/// indices of ModelVariables), FMI 3.0 `<Output valueReference dependencies>` (value
/// references). An output depends on the inputs among its dependencies, on every input
/// when it gives none.
void read_dependencies(const XMLElement* root, int major,
                       const std::vector<std::uint32_t>& index_to_vr, FmuDescription& d) {
  std::map<std::uint32_t, std::size_t> input_of_vr;
  std::vector<std::size_t> all_inputs;
  for (std::size_t i = 0; i < d.variables.size(); ++i)
    if (d.variables[i].causality == FmuCausality::input) {
      input_of_vr[d.variables[i].value_reference] = i;
      all_inputs.push_back(i);
    }
  std::map<std::uint32_t, std::string> listed;  // output value reference -> dependencies
  std::set<std::uint32_t> without_list;
  const XMLElement* structure = root->FirstChildElement("ModelStructure");
  if (structure != nullptr) {
    const XMLElement* parent = major == 2 ? structure->FirstChildElement("Outputs") : structure;
    const char* tag = major == 2 ? "Unknown" : "Output";
    for (const XMLElement* o = parent ? parent->FirstChildElement(tag) : nullptr; o != nullptr;
         o = o->NextSiblingElement(tag)) {
      std::uint32_t vr = 0;
      if (major == 2) {
        const unsigned long index = std::strtoul(attribute(o, "index", "0").c_str(), nullptr, 10);
        if (index == 0 || index > index_to_vr.size())
          throw FmuError("ModelStructure/Outputs: index=\"" + attribute(o, "index") +
                         "\" names no variable (line " + std::to_string(o->GetLineNum()) + ")");
        vr = index_to_vr[index - 1];
      } else {
        vr = static_cast<std::uint32_t>(
            std::strtoul(attribute(o, "valueReference").c_str(), nullptr, 10));
      }
      if (o->Attribute("dependencies") == nullptr)
        without_list.insert(vr);
      else
        listed[vr] = attribute(o, "dependencies");
    }
  }
  for (FmuVariable& v : d.variables) {
    if (v.causality != FmuCausality::output) continue;
    const auto given = listed.find(v.value_reference);
    if (given == listed.end()) {  // no list (or not in ModelStructure): every input
      v.depends_on = all_inputs;
      continue;
    }
    const char* text = given->second.c_str();
    while (*text != '\0') {
      char* end = nullptr;
      const unsigned long n = std::strtoul(text, &end, 10);
      if (end == text) break;
      text = end;
      std::uint32_t vr = static_cast<std::uint32_t>(n);
      if (major == 2) {
        if (n == 0 || n > index_to_vr.size()) continue;
        vr = index_to_vr[n - 1];
      }
      const auto input = input_of_vr.find(vr);
      if (input != input_of_vr.end() &&
          std::find(v.depends_on.begin(), v.depends_on.end(), input->second) == v.depends_on.end())
        v.depends_on.push_back(input->second);
    }
    std::sort(v.depends_on.begin(), v.depends_on.end());
  }
}

}  // namespace

FmuDescription parse_fmu_description(const std::string& xml,
                                     const std::vector<std::string>& entries) {
  tinyxml2::XMLDocument doc;
  if (doc.Parse(xml.data(), xml.size()) != tinyxml2::XML_SUCCESS)
    throw FmuError(std::string("modelDescription.xml is not well-formed XML: ") + doc.ErrorStr());
  const XMLElement* root = doc.FirstChildElement("fmiModelDescription");
  if (root == nullptr) throw FmuError("modelDescription.xml has no fmiModelDescription element");
  FmuDescription d;
  d.fmi_version = attribute(root, "fmiVersion");
  if (d.fmi_version == "2.0" || d.fmi_version.rfind("2.0.", 0) == 0)
    d.fmi_major = 2;
  else if (d.fmi_version.rfind("3.", 0) == 0)
    d.fmi_major = 3;
  else
    throw FmuError("fmiVersion \"" + d.fmi_version +
                   "\" is not supported (FMI 2.0 and 3.x co-simulation are)");
  d.model_name = attribute(root, "modelName");
  d.token = attribute(root, d.fmi_major == 2 ? "guid" : "instantiationToken");
  d.generation_tool = attribute(root, "generationTool");
  d.description = attribute(root, "description");
  const XMLElement* cs = root->FirstChildElement("CoSimulation");
  if (cs == nullptr)
    throw FmuError("no CoSimulation element: the FMU is not for co-simulation" +
                   std::string(root->FirstChildElement("ModelExchange")
                                   ? " (model exchange only, which is not supported)"
                                   : ""));
  d.model_identifier = attribute(cs, "modelIdentifier");
  if (d.model_identifier.empty()) throw FmuError("CoSimulation has no modelIdentifier");
  d.can_be_instantiated_only_once_per_process =
      attribute(cs, "canBeInstantiatedOnlyOncePerProcess") == "true";
  d.binary_entry = std::string("binaries/") + (d.fmi_major == 2 ? "linux64" : "x86_64-linux") +
                   "/" + d.model_identifier + ".so";
  if (std::find(entries.begin(), entries.end(), d.binary_entry) == entries.end()) {
    std::string found;
    for (const std::string& e : entries)
      if (e.rfind("binaries/", 0) == 0 && e.back() != '/') found += (found.empty() ? "" : ", ") + e;
    throw FmuError("no binary for this platform (" + d.binary_entry + "); the FMU holds " +
                   (found.empty() ? std::string("no binaries") : found));
  }
  const std::map<std::string, std::string> units = declared_units(root, d.fmi_major);
  const XMLElement* variables = root->FirstChildElement("ModelVariables");
  if (variables == nullptr) throw FmuError("modelDescription.xml has no ModelVariables");
  std::vector<std::uint32_t> index_to_vr;    // FMI 2.0 ModelStructure indices
  std::map<std::string, std::string> ports;  // port -> variable name, for collisions
  for (const XMLElement* e = variables->FirstChildElement(); e != nullptr;
       e = e->NextSiblingElement()) {
    FmuVariable v;
    const bool used = read_variable(e, d.fmi_major, units, v);
    index_to_vr.push_back(v.value_reference);
    if (!used) continue;
    const auto [other, fresh] = ports.emplace(v.port, v.name);
    if (!fresh)
      throw FmuError("variables \"" + other->second + "\" and \"" + v.name +
                     "\" both read as the port `" + v.port + "`");
    d.variables.push_back(std::move(v));
  }
  read_dependencies(root, d.fmi_major, index_to_vr, d);
  if (d.of(FmuCausality::output).empty())
    throw FmuError("the FMU has no variable of causality output");
  return d;
}

FmuDescription read_fmu_description(const std::string& fmu_path) {
  const FmuArchive archive(fmu_path);
  return parse_fmu_description(archive.read("modelDescription.xml"), archive.entries());
}

}  // namespace cosim
