#include "cosim/check.hpp"

#include <iostream>

namespace cosim {
namespace {

const char* kImplementations[] = {"builtin", "replay", "external", "exec"};

std::string unit_of(const std::string& unit) { return unit.empty() ? "1" : unit; }

std::string milliseconds(SimTimeNs ns) {
  std::string text = std::to_string(static_cast<double>(ns) / 1e6);
  text.erase(text.find_last_not_of('0') + 1);
  if (!text.empty() && text.back() == '.') text.pop_back();
  return text;
}

}  // namespace

void describe_system(const Scenario& scenario, std::ostream& out) {
  const SystemStructure& system = scenario.structure;
  const auto count = [](std::size_t n, const char* what) {
    return std::to_string(n) + " " + what + (n == 1 ? "" : "s");
  };
  out << scenario.name << " (" << scenario.file
      << "): " << count(system.components.size(), "component") << ", "
      << count(system.connections.size(), "connection")
      << ", up to t = " << static_cast<double>(scenario.end.max_time_ns) / 1e9 << " s\n";
  for (const ComponentDecl& c : system.components) {
    out << "\n"
        << c.name << ": kind " << c.kind << ", every " << milliseconds(c.period_ns) << " ms, "
        << kImplementations[static_cast<int>(c.implementation)]
        << (c.host.empty() ? "" : " on " + c.host) << "\n";
    for (const InputSpec& in : c.interface.inputs) {
      out << "  in  " << in.name << " [" << unit_of(in.unit) << "]";
      const std::vector<const Connection*> sources = system.sources_of(c.name, in.name);
      if (sources.empty()) out << (in.has_default ? " = " + in.default_text : " (not connected)");
      for (std::size_t i = 0; i < sources.size(); ++i)
        out << (i == 0 ? " <- " : " + ") << sources[i]->from.text();
      out << "\n";
    }
    for (const OutputSpec& o : c.interface.outputs) {
      out << "  out " << o.name << " [" << unit_of(o.unit) << "]";
      if (!o.depends_on.empty()) {
        out << " (depends on";
        for (const std::string& d : o.depends_on) out << " " << d;
        out << ")";
      }
      std::string readers;
      for (const Connection& k : system.connections)
        if (k.from.component == c.name && k.from.port == o.name)
          readers += (readers.empty() ? " -> " : ", ") + k.to.text();
      out << readers << "\n";
    }
    for (const TopicSpec& t : system.topics_of(c)) out << "  topic " << t.name << "\n";
  }
}

int check_scenarios(const std::vector<std::string>& paths) {
  for (std::size_t i = 0; i < paths.size(); ++i) {
    const Scenario scenario = load_scenario(paths[i]);
    if (i > 0) std::cout << "\n";
    describe_system(scenario, std::cout);
  }
  return 0;
}

}  // namespace cosim
