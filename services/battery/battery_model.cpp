#include "battery/battery_model.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <sstream>
#include <stdexcept>

namespace cosim {
namespace {

std::string number(double x) {
  std::ostringstream text;
  text << x;
  return text.str();
}

std::string problem(const char* key, const std::string& what) {
  return std::string(key) + ": " + what;
}

}  // namespace

std::string BatteryConfig::validate() const {
  // ocv_soc: a table over the whole SoC range [0, 1].
  if (ocv_soc.size() < 2) {
    return problem("ocv_soc", "needs at least 2 breakpoints (SoC 0 and 1), got " +
                                  std::to_string(ocv_soc.size()));
  }
  for (std::size_t i = 0; i < ocv_soc.size(); ++i) {
    if (!std::isfinite(ocv_soc[i])) {
      return problem("ocv_soc", "entry " + std::to_string(i) + " is not a finite number");
    }
    if (i > 0 && !(ocv_soc[i] > ocv_soc[i - 1])) {
      return problem("ocv_soc", "must be strictly increasing, entry " + std::to_string(i) + " (" +
                                    number(ocv_soc[i]) + ") is not above entry " +
                                    std::to_string(i - 1) + " (" + number(ocv_soc[i - 1]) + ")");
    }
  }
  if (ocv_soc.front() != 0.0) {
    return problem("ocv_soc", "must start at SoC 0, starts at " + number(ocv_soc.front()));
  }
  if (ocv_soc.back() != 1.0) {
    return problem("ocv_soc", "must end at SoC 1, ends at " + number(ocv_soc.back()));
  }
  // ocv_voltage_v: one positive voltage per breakpoint.
  if (ocv_voltage_v.size() != ocv_soc.size()) {
    return problem("ocv_voltage_v", "has " + std::to_string(ocv_voltage_v.size()) +
                                        " entries, ocv_soc has " + std::to_string(ocv_soc.size()));
  }
  for (std::size_t i = 0; i < ocv_voltage_v.size(); ++i) {
    if (!(std::isfinite(ocv_voltage_v[i]) && ocv_voltage_v[i] > 0.0)) {
      return problem("ocv_voltage_v", "entry " + std::to_string(i) + " must be > 0, got " +
                                          number(ocv_voltage_v[i]));
    }
  }
  if (!(std::isfinite(capacity_ah) && capacity_ah > 0.0)) {
    return problem("capacity_ah", "must be > 0, got " + number(capacity_ah));
  }
  if (!(std::isfinite(series_resistance_ohm) && series_resistance_ohm >= 0.0)) {
    return problem("series_resistance_ohm", "must be >= 0, got " + number(series_resistance_ohm));
  }
  if (!(std::isfinite(rc_resistance_ohm) && rc_resistance_ohm >= 0.0)) {
    return problem("rc_resistance_ohm", "must be >= 0, got " + number(rc_resistance_ohm));
  }
  if (!(std::isfinite(rc_capacitance_f) && rc_capacitance_f >= 0.0)) {
    return problem("rc_capacitance_f", "must be >= 0, got " + number(rc_capacitance_f));
  }
  if (rc_resistance_ohm > 0.0 && !(rc_capacitance_f > 0.0)) {
    return problem("rc_capacitance_f",
                   "must be > 0 when rc_resistance_ohm > 0, got " + number(rc_capacitance_f));
  }
  if (!(initial_soc >= 0.0 && initial_soc <= 1.0)) {
    return problem("initial_soc", "must be in [0, 1], got " + number(initial_soc));
  }
  return "";
}

namespace {

const BatteryConfig& validated(const BatteryConfig& config) {
  const std::string why = config.validate();
  if (!why.empty()) throw std::invalid_argument(why);
  return config;
}

}  // namespace

BatteryModel::BatteryModel(const BatteryConfig& config)
    : ocv_soc_(validated(config).ocv_soc),
      ocv_voltage_v_(config.ocv_voltage_v),
      capacity_as_(3600.0 * config.capacity_ah),
      series_resistance_ohm_(config.series_resistance_ohm),
      rc_resistance_ohm_(config.rc_resistance_ohm),
      rc_time_constant_s_(config.rc_resistance_ohm * config.rc_capacitance_f),
      soc_(config.initial_soc) {}

double BatteryModel::open_circuit_voltage_v(double soc) const {
  if (!(soc > ocv_soc_.front())) return ocv_voltage_v_.front();
  if (soc >= ocv_soc_.back()) return ocv_voltage_v_.back();
  // The segment [s_i, s_i+1) holding soc: s_i is the last breakpoint not above it, so at a
  // breakpoint the fraction is exactly 0 and the table value comes back unchanged.
  const std::size_t i =
      static_cast<std::size_t>(std::upper_bound(ocv_soc_.begin(), ocv_soc_.end(), soc) -
                               ocv_soc_.begin()) -
      1;
  // OCV = v_i + (v_i+1 - v_i) (soc - s_i) / (s_i+1 - s_i)
  const double fraction = (soc - ocv_soc_[i]) / (ocv_soc_[i + 1] - ocv_soc_[i]);
  return ocv_voltage_v_[i] + (ocv_voltage_v_[i + 1] - ocv_voltage_v_[i]) * fraction;
}

BatteryOutputs BatteryModel::step(const BatteryInputs& inputs, double step_s) {
  const double current_a = inputs.current_a;
  BatteryOutputs out;
  out.soc = soc_;
  out.current_a = current_a;
  out.open_circuit_voltage_v = open_circuit_voltage_v(soc_);
  out.rc_voltage_v = rc_voltage_v_;
  // V = OCV(SoC) - R0 I - V_RC
  out.terminal_voltage_v =
      out.open_circuit_voltage_v - series_resistance_ohm_ * current_a - rc_voltage_v_;
  out.empty = empty_;
  out.full = full_;

  // SoC(k+1) = SoC(k) - I dt / (3600 C_Ah), pinned to [0, 1] with the limit flagged. Landing
  // exactly on a limit leaves its flag as it was.
  double next_soc = soc_ - current_a * step_s / capacity_as_;
  if (next_soc < 0.0) {
    next_soc = 0.0;
    empty_ = true;
  } else if (next_soc > 0.0) {
    empty_ = false;
  }
  if (next_soc > 1.0) {
    next_soc = 1.0;
    full_ = true;
  } else if (next_soc < 1.0) {
    full_ = false;
  }
  soc_ = next_soc;

  // V_RC(k+1) = V_RC(k) e^(-dt/tau) + R1 I (1 - e^(-dt/tau)); 1 - e^x is taken as -expm1(x),
  // which keeps its precision for steps much shorter than tau.
  if (rc_resistance_ohm_ > 0.0) {
    const double exponent = -step_s / rc_time_constant_s_;
    const double decay = std::exp(exponent);
    const double rise = -std::expm1(exponent);
    rc_voltage_v_ = rc_voltage_v_ * decay + rc_resistance_ohm_ * current_a * rise;
  }
  return out;
}

}  // namespace cosim
