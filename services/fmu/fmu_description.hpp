#pragma once
// An FMU as the scenario loader sees it: what its modelDescription.xml declares (FMI 2.0 or
// 3.x, co-simulation), read from the archive without unpacking it, and the checks that an
// FMU can be played here (a zip, a model description, a CoSimulation element, a binary
// for this platform, variables of supported types). Plain C++: no DDS.
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace cosim {

/// What is wrong with an FMU file, in one line (no file name: the caller names it).
class FmuError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A variable's type: FMI 2.0's Real, Integer and Boolean, FMI 3.0's numeric types and
/// Boolean. Others (strings, binaries, clocks, enumerations, arrays) are refused at load.
enum class FmuType {
  float64,
  float32,
  int8,
  uint8,
  int16,
  uint16,
  int32,
  uint32,
  int64,
  uint64,
  boolean
};
const char* to_string(FmuType type);
bool is_integer(FmuType type);

enum class FmuCausality { parameter, input, output, other };

struct FmuVariable {
  std::string name;  ///< as the FMU names it
  /// The name as a port, parameter key and recording column: each character outside
  /// [A-Za-z0-9_] replaced by `_` (and `_` put first if it starts with a digit).
  std::string port;
  FmuCausality causality = FmuCausality::other;
  std::string variability;  ///< "fixed", "tunable", "continuous", ...
  FmuType type = FmuType::float64;
  std::uint32_t value_reference = 0;
  bool has_start = false;
  double start = 0.0;
  bool has_min = false;
  double min = 0.0;
  bool has_max = false;
  double max = 0.0;
  std::string unit;  ///< "" when the FMU declares none
  std::string description;
  /// An output's inputs of the same instant (indices into FmuDescription::variables): its
  /// direct feedthrough, from ModelStructure (all inputs when it lists none).
  std::vector<std::size_t> depends_on;
};

struct FmuDescription {
  std::string fmi_version;  ///< as declared: "2.0", "3.0", ...
  int fmi_major = 0;        ///< 2 or 3
  std::string model_name;
  std::string model_identifier;  ///< of the CoSimulation element: names the binary
  std::string token;             ///< FMI 2.0 guid, FMI 3.0 instantiationToken
  std::string generation_tool;
  std::string description;
  bool can_be_instantiated_only_once_per_process = false;
  /// The binary in the archive: binaries/linux64/<id>.so (FMI 2), binaries/x86_64-linux/
  /// <id>.so (FMI 3).
  std::string binary_entry;
  /// The variables of causality parameter, input and output (others are not kept), in
  /// the model description's order.
  std::vector<FmuVariable> variables;

  const FmuVariable* find(const std::string& port) const;
  /// The variables of one causality, in order.
  std::vector<const FmuVariable*> of(FmuCausality causality) const;
};

/// Reads and checks an FMU archive (FmuError naming the cause).
FmuDescription read_fmu_description(const std::string& fmu_path);

/// Reads a model description from its XML text (FmuError naming the cause); `entries`
/// lists the archive's files, for the binary's check.
FmuDescription parse_fmu_description(const std::string& xml,
                                     const std::vector<std::string>& entries);

/// `name` with each character outside [A-Za-z0-9_] replaced by `_`, and `_` first if it
/// would start with a digit.
std::string fmu_port_name(const std::string& name);

}  // namespace cosim
