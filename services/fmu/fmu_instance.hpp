#pragma once
// One instance of a co-simulation FMU, driven through FMI 2.0 or FMI 3.0 behind one
// interface: unpacked into a directory of its own, its binary loaded with dlopen, its
// log messages through spdlog tagged with the component. Plain C++: no DDS.
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "fmu/fmu_description.hpp"

namespace cosim {

/// An FMU unpacked once and its binary loaded; shared by the instances made from it in
/// one process. Removed (and unloaded) when the last of them goes.
class FmuBinary;

/// A parameter's value as the scenario sets it (numbers as doubles; integers and
/// Booleans exact in them).
struct FmuStartValue {
  const FmuVariable* variable = nullptr;
  double value = 0.0;
};

class FmuInstance {
 public:
  /// Unpacks (or shares) `fmu_path`, instantiates the FMU as `instance_name` for
  /// co-simulation, sets `parameters` and goes through initialization at time 0 (FmuError
  /// naming the call that failed and the FMU's last message).
  static std::unique_ptr<FmuInstance> open(const std::string& fmu_path,
                                           std::shared_ptr<const FmuDescription> description,
                                           const std::string& instance_name,
                                           const std::vector<FmuStartValue>& parameters);
  virtual ~FmuInstance() = default;

  /// Sets variables (inputs), values in their order (FmuError on an error status).
  virtual void set(const std::vector<const FmuVariable*>& variables,
                   const std::vector<double>& values) = 0;
  /// Gets variables (outputs) into `values`, in their order.
  virtual void get(const std::vector<const FmuVariable*>& variables,
                   std::vector<double>& values) = 0;
  /// One communication step from `time_s` to `time_s + step_s` (FmuError when the FMU
  /// returns Discard, Error or Fatal, or asks to terminate).
  virtual void do_step(double time_s, double step_s) = 0;
  /// The FMU's last log message ("" if none).
  virtual std::string last_message() const = 0;
};

}  // namespace cosim
