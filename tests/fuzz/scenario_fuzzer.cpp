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
// Known third-party bug, checked before the loader runs: yaml-cpp 0.7 (Debian 12)
// YAML::LoadAll, which the loader calls, never returns on some inputs (a lone ",": the
// parser reports an empty document forever without consuming the token, and LoadAll
// collects them until memory runs out; jbeder/yaml-cpp#1040, fixed upstream by PR #1319).
// Such an input aborts at once with a message naming the bug instead of as a libFuzzer
// timeout/OOM. COSIM_FUZZ_SKIP_YAMLCPP_LOADALL_LOOP=1 skips these inputs instead, to keep
// fuzzing the loader behind it until the loader stops using LoadAll.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <typeinfo>

#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/exceptions.h>
#include <yaml-cpp/parser.h>

#include <sstream>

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

/// Sees where each document starts; the rest of the events are of no interest.
class DocumentStarts : public YAML::EventHandler {
 public:
  int last_pos = -1;
  bool stuck = false;  ///< a document started where the previous one did: no progress
  void OnDocumentStart(const YAML::Mark& mark) override {
    stuck = stuck || mark.pos == last_pos;
    last_pos = mark.pos;
  }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
  void OnAlias(const YAML::Mark&, YAML::anchor_t) override {}
  void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t,
                const std::string&) override {}
  void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t,
                       YAML::EmitterStyle::value) override {}
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t,
                  YAML::EmitterStyle::value) override {}
  void OnMapEnd() override {}
};

/// Whether YAML::LoadAll(text) would loop forever (see the top of this file). Walks the
/// documents as LoadAll does, but stops when one starts without the parser having moved.
bool yaml_cpp_loadall_loops(const std::string& text) {
  std::istringstream in(text);
  YAML::Parser parser(in);
  DocumentStarts starts;
  try {
    // A document takes at least one byte; more documents than bytes is a loop too.
    for (std::size_t docs = 0; docs <= text.size() + 1; ++docs) {
      if (!parser.HandleNextDocument(starts)) return false;
      if (starts.stuck) return true;
    }
    return true;
  } catch (const YAML::Exception&) {
    return false;  // LoadAll throws the same; the loader turns it into a ScenarioError
  }
}

bool skip_yaml_cpp_loop() {
  static const bool skip = [] {
    const char* env = std::getenv("COSIM_FUZZ_SKIP_YAMLCPP_LOADALL_LOOP");
    return env != nullptr && env[0] != '\0' && std::string(env) != "0";
  }();
  return skip;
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
  if (yaml_cpp_loadall_loops(text)) {
    if (skip_yaml_cpp_loop()) return -1;
    bug("known yaml-cpp bug", "YAML::LoadAll never returns on this input (jbeder/yaml-cpp#1040); "
        "cosim::parse_scenario would hang and exhaust memory");
  }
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
