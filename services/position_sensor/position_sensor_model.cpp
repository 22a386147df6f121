#include "position_sensor/position_sensor_model.hpp"

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace cosim {
namespace {

static_assert(std::numeric_limits<double>::is_iec559,
              "GaussianNoise's bit-identical sequence needs IEEE-754 doubles");

std::string show(double value) {
  std::ostringstream out;
  out.precision(12);
  out << value;
  return out.str();
}

/// One SplitMix64 output from state x (Steele, Lea & Flood 2014): a bijection on 64 bits.
std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}

}  // namespace

std::string PositionSensorConfig::validate() const {
  auto finite_at_least_zero = [](const char* key, double value) -> std::string {
    if (std::isfinite(value) && value >= 0.0) return "";
    return std::string(key) + ": must be a finite number >= 0, got " + show(value);
  };
  for (const std::string& problem :
       {finite_at_least_zero("noise_std_m", noise_std_m),
        finite_at_least_zero("resolution_m", resolution_m),
        finite_at_least_zero("speed_filter_time_constant_s", speed_filter_time_constant_s)}) {
    if (!problem.empty()) return problem;
  }
  if (!std::isfinite(initial_speed_mps)) {
    return "initial_speed_mps: must be a finite number, got " + show(initial_speed_mps);
  }
  return "";
}

GaussianNoise::GaussianNoise(std::uint64_t seed, std::uint64_t stream_index)
    : engine_(splitmix64(splitmix64(seed) ^ stream_index)) {}

double GaussianNoise::next() {
  if (has_spare_) {
    has_spare_ = false;
    return spare_;
  }
  // The top 53 bits k of an output as k 2^-52 - 1: exact, uniform on [-1, 1).
  auto uniform_signed = [this] {
    return std::ldexp(static_cast<double>(engine_() >> 11), -52) - 1.0;
  };
  double u = 0.0;
  double v = 0.0;
  double s = 0.0;
  do {
    u = uniform_signed();
    v = uniform_signed();
    s = std::fma(u, u, v * v);
  } while (s >= 1.0 || s == 0.0);
  // Marsaglia polar: (u f, v f) with f = sqrt(-2 ln(s) / s) are two independent N(0, 1).
  const double factor = std::sqrt(-2.0 * std::log(s) / s);
  spare_ = v * factor;
  has_spare_ = true;
  return u * factor;
}

PositionSensorModel::PositionSensorModel(const PositionSensorConfig& config,
                                         std::uint64_t stream_index)
    : config_(config),
      noise_(config.seed, stream_index),
      estimated_speed_mps_(config.initial_speed_mps) {
  if (std::string problem = config_.validate(); !problem.empty()) {
    throw std::invalid_argument(problem);
  }
}

PositionSensorOutputs PositionSensorModel::step(const PositionSensorInputs& in, double step_s) {
  if (!(step_s > 0.0) || !std::isfinite(step_s)) {
    throw std::invalid_argument("position sensor: step_s must be a finite number > 0, got " +
                                show(step_s));
  }
  PositionSensorOutputs out;
  // x_noisy = x + sigma n  (no draw at all without noise)
  double position_m = in.position_m;
  if (config_.noise_std_m > 0.0)
    position_m = std::fma(config_.noise_std_m, noise_.next(), position_m);
  // x_meas = round(x_noisy / q) q
  if (config_.resolution_m > 0.0) {
    position_m = std::round(position_m / config_.resolution_m) * config_.resolution_m;
  }
  out.measured_position_m = position_m;
  if (has_previous_) {
    // s_raw = (x_meas,k - x_meas,k-1) / dt
    const double raw_speed_mps = (position_m - previous_measured_position_m_) / step_s;
    if (config_.speed_filter_time_constant_s > 0.0) {
      // s_k = s_k-1 + a (s_raw - s_k-1),  a = 1 - exp(-dt / T)
      const double gain = -std::expm1(-step_s / config_.speed_filter_time_constant_s);
      estimated_speed_mps_ =
          std::fma(gain, raw_speed_mps - estimated_speed_mps_, estimated_speed_mps_);
    } else {
      estimated_speed_mps_ = raw_speed_mps;
    }
  }
  out.estimated_speed_mps = estimated_speed_mps_;
  previous_measured_position_m_ = position_m;
  has_previous_ = true;
  return out;
}

}  // namespace cosim
