#pragma once
// A component's `parameters:` map as its kind reads it: typed values with defaults, each
// bad value a ScenarioError naming the file, the dotted key and the line. Unknown keys are
// refused (with did-you-mean) before the kind sees the map.
#include <limits>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "cosim/scenario_error.hpp"
#include "cosim/sim_time.hpp"

namespace cosim {

/// The numbers a parameter accepts: an interval, each end open or closed.
struct NumberRange {
  double lo = -std::numeric_limits<double>::infinity();
  bool lo_open = false;
  double hi = std::numeric_limits<double>::infinity();
  bool hi_open = false;
  static NumberRange positive() { return {0.0, true}; }
  static NumberRange non_negative() { return {0.0, false}; }
  static NumberRange closed(double lo, double hi) { return {lo, false, hi, false}; }
  static NumberRange open(double lo, double hi) { return {lo, true, hi, true}; }
  /// (lo, hi]
  static NumberRange left_open(double lo, double hi) { return {lo, true, hi, false}; }
};

class Parameters {
 public:
  class Impl;
  explicit Parameters(std::shared_ptr<const Impl> impl);

  bool has(const std::string& key) const;
  /// Every key given, in file order.
  std::vector<std::string> keys() const;
  /// Those of `keys` that are given, in file order.
  std::vector<std::string> present(const std::vector<std::string>& keys) const;
  /// Refuses the first of `keys` that is given, saying `why`.
  void forbid(const std::vector<std::string>& keys, const std::string& why) const;
  /// Keys that go together: if one is given, all must be.
  void require_all(const std::vector<std::string>& group) const;
  /// A finite number in `range`; `fallback` when absent.
  double number(const std::string& key, double fallback, NumberRange range = {}) const;
  /// A number that must be given.
  double required_number(const std::string& key, NumberRange range = {}) const;
  /// A list of finite numbers in `range` (at least one); `fallback` when absent.
  std::vector<double> numbers(const std::string& key, std::vector<double> fallback,
                              NumberRange range = {}) const;
  /// A non-negative whole number; `fallback` when absent.
  unsigned long long whole_number(const std::string& key, unsigned long long fallback) const;
  std::string text(const std::string& key, const std::string& fallback) const;
  /// true or false (YAML 1.2 spellings); `fallback` when absent.
  bool flag(const std::string& key, bool fallback) const;
  /// A duration given in seconds, as whole nanoseconds; `fallback` when absent.
  SimTimeNs seconds(const std::string& key, SimTimeNs fallback, NumberRange range = {}) const;
  /// A nested map holding only `keys`; absent, an empty one.
  Parameters child(const std::string& key, const std::vector<std::string>& keys) const;
  /// The entries of a non-empty list of maps, each holding only `keys`.
  std::vector<Parameters> maps(const std::string& key, const std::vector<std::string>& keys) const;
  /// One of `options`; `fallback` when absent.
  std::string choice(const std::string& key, const std::string& fallback,
                     const std::vector<std::string>& options) const;
  /// Nothing when `problem` is "", else the error it names: `problem` is "KEY: what is
  /// wrong", as a model's validate() gives it.
  void check(const std::string& problem) const;
  /// An error about `key` ("" for the map itself), on its line when known.
  [[noreturn]] void fail(const std::string& key, const std::string& problem) const;
  /// The dotted path of `key` ("components.battery.parameters.capacity_ah").
  std::string path(const std::string& key) const;

 private:
  std::shared_ptr<const Impl> impl_;
};

}  // namespace cosim
