#include "speed_controller/speed_controller_model.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace cosim {
namespace {

std::string show(double value) {
  std::ostringstream out;
  out.precision(12);
  out << value;
  return out.str();
}

}  // namespace

std::string SpeedControllerConfig::validate() const {
  auto finite_at_least_zero = [](const char* key, double value) -> std::string {
    if (std::isfinite(value) && value >= 0.0) return "";
    return std::string(key) + ": must be a finite number >= 0, got " + show(value);
  };
  auto finite_in_unit_interval = [](const char* key, double value) -> std::string {
    if (std::isfinite(value) && value >= 0.0 && value <= 1.0) return "";
    return std::string(key) + ": must be a finite number in [0, 1], got " + show(value);
  };
  for (const std::string& problem : {finite_at_least_zero("proportional_gain", proportional_gain),
                                     finite_at_least_zero("integral_gain", integral_gain),
                                     finite_in_unit_interval("duty_min", duty_min),
                                     finite_in_unit_interval("duty_max", duty_max)}) {
    if (!problem.empty()) return problem;
  }
  if (!(duty_max > duty_min)) {
    return "duty_max: must be greater than duty_min (" + show(duty_min) + "), got " +
           show(duty_max);
  }
  if (std::string problem = finite_in_unit_interval("feedforward_duty", feedforward_duty);
      !problem.empty()) {
    return problem;
  }
  if (profile_time_s.empty()) return "profile_time_s: must have at least one point";
  for (std::size_t i = 0; i < profile_time_s.size(); ++i) {
    const double t = profile_time_s[i];
    if (!std::isfinite(t) || t < 0.0) {
      return "profile_time_s: must be finite numbers >= 0, got " + show(t) + " at index " +
             std::to_string(i);
    }
    if (i > 0 && !(t > profile_time_s[i - 1])) {
      return "profile_time_s: must be strictly increasing, got " + show(t) + " after " +
             show(profile_time_s[i - 1]) + " at index " + std::to_string(i);
    }
  }
  if (profile_speed_mps.size() != profile_time_s.size()) {
    return "profile_speed_mps: must have one point per profile_time_s point (" +
           std::to_string(profile_time_s.size()) + "), got " +
           std::to_string(profile_speed_mps.size());
  }
  for (std::size_t i = 0; i < profile_speed_mps.size(); ++i) {
    if (!std::isfinite(profile_speed_mps[i])) {
      return "profile_speed_mps: must be finite numbers, got " + show(profile_speed_mps[i]) +
             " at index " + std::to_string(i);
    }
  }
  if (profile_interpolation != ProfileInterpolation::linear &&
      profile_interpolation != ProfileInterpolation::hold) {
    return "profile_interpolation: must be linear or hold";
  }
  if (!std::isfinite(initial_integral)) {
    return "initial_integral: must be a finite number, got " + show(initial_integral);
  }
  return "";
}

SpeedControllerModel::SpeedControllerModel(const SpeedControllerConfig& config)
    : config_(config), integral_(config.initial_integral) {
  if (std::string problem = config_.validate(); !problem.empty()) {
    throw std::invalid_argument(problem);
  }
}

double SpeedControllerModel::target_speed_mps(double time_s) const {
  const std::vector<double>& times = config_.profile_time_s;
  const std::vector<double>& speeds = config_.profile_speed_mps;
  if (time_s <= times.front()) return speeds.front();
  if (time_s >= times.back()) return speeds.back();
  // times[i] <= time_s < times[i + 1]: the first point after time_s is i + 1.
  const std::size_t next = static_cast<std::size_t>(
      std::upper_bound(times.begin(), times.end(), time_s) - times.begin());
  const std::size_t i = next - 1;
  if (config_.profile_interpolation == ProfileInterpolation::hold) return speeds[i];
  // v = v_i + (v_i+1 - v_i) (t - t_i) / (t_i+1 - t_i)
  const double fraction = (time_s - times[i]) / (times[next] - times[i]);
  return speeds[i] + (speeds[next] - speeds[i]) * fraction;
}

SpeedControllerOutputs SpeedControllerModel::step(const SpeedControllerInputs& in, double time_s,
                                                  double step_s) {
  SpeedControllerOutputs out;
  out.target_speed_mps = target_speed_mps(time_s);
  // e_k = v_target(t_k) - v_measured,k
  out.error_mps = out.target_speed_mps - in.measured_speed_mps;
  out.integral = integral_;
  // u_k = Kp e_k + I_k + d_ff,  duty_k = clamp(u_k, duty_min, duty_max)
  const double unclamped_duty =
      config_.proportional_gain * out.error_mps + integral_ + config_.feedforward_duty;
  out.duty = std::clamp(unclamped_duty, config_.duty_min, config_.duty_max);
  // I_k+1 = I_k + Ki dt e_k, skipped when it would push further into a held limit.
  const bool deepens_upper = unclamped_duty >= config_.duty_max && out.error_mps > 0.0;
  const bool deepens_lower = unclamped_duty <= config_.duty_min && out.error_mps < 0.0;
  if (!deepens_upper && !deepens_lower) {
    integral_ += config_.integral_gain * step_s * out.error_mps;
  }
  return out;
}

}  // namespace cosim
