// libFuzzer target: the scenario loader (common/src/scenario.cpp) on arbitrary text.
//
// Contract checked for every input:
//  - parse_scenario either returns a Scenario or throws cosim::ScenarioError;
//    any other exception (a yaml-cpp exception escaping the loader, std::logic_error,
//    std::filesystem_error, bad_alloc, ...) is a bug and aborts;
//  - a ScenarioError's what() is one line ("FILE: KEY: problem"): it starts with
//    "fuzz.yaml: " and holds no '\n' (nor '\r');
//  - no crash, hang or sanitizer report (libFuzzer and ASan/UBSan catch those).
//
// History: this target found that yaml-cpp 0.7's YAML::LoadAll never returns on some
// inputs (a lone ","; jbeder/yaml-cpp#1040); the loader now counts documents itself and
// refuses such input as a syntax error (fixture bad_scenarios/yaml_lone_comma.yaml).
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <typeinfo>

#include "cosim/scenario.hpp"

namespace {

constexpr const char* kFile = "fuzz.yaml";

[[noreturn]] void bug(const char* what, const std::string& detail) {
  std::fprintf(stderr, "scenario_fuzzer: %s: %s\n", what, detail.c_str());
  std::fflush(stderr);
  std::abort();
}

void check_one_line(const cosim::ScenarioError& error) {
  const std::string message = error.what();
  const std::string prefix = std::string(kFile) + ": ";
  if (message.compare(0, prefix.size(), prefix) != 0)
    bug("ScenarioError does not start with \"fuzz.yaml: \"", message);
  if (message.find('\n') != std::string::npos || message.find('\r') != std::string::npos)
    bug("ScenarioError is not one line", message);
  if (error.file() != kFile) bug("ScenarioError::file() is not the given file", error.file());
}


}  // namespace

// UB is a bug: stop at the first report (UBSAN_OPTIONS adds to or overrides this).
extern "C" const char* __ubsan_default_options() {
  return "halt_on_error=1:print_stacktrace=1";
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  // Scenario files are small; megabyte inputs only slow the search down.
  if (size > 64 * 1024) return -1;  // -1: not added to the corpus
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const cosim::Scenario scenario = cosim::parse_scenario(text, kFile);
    // An accepted scenario must be usable: the loader promises these.
    if (scenario.vehicle_ids.empty()) bug("accepted scenario without vehicles", text);
    if (scenario.name.empty()) bug("accepted scenario without a name", text);
  } catch (const cosim::ScenarioError& error) {
    check_one_line(error);
  } catch (const std::exception& error) {
    bug((std::string("unexpected ") + typeid(error).name()).c_str(), error.what());
  } catch (...) {
    bug("unexpected non-std exception", "");
  }
  return 0;
}
